"""Scans of the wrinkling threshold over the problem's parameters.

``grid`` (the points and their continuation runs), ``table`` (the labelled
result table, CSV / HDF5), ``schema`` (its columns and the row of a point),
``drivers`` (:func:`scan`: serial and MPI runs, files, resume).
"""
from .grid import DEFAULT_CHAIN, PROBLEM_KEYS, SHEET_KEYS, Point, grid_points
from .table import FILL, TIMING_COLUMNS, ScanTable, file_format
from .drivers import scan

__all__ = ["scan", "ScanTable", "grid_points", "Point", "DEFAULT_CHAIN", "PROBLEM_KEYS",
           "SHEET_KEYS", "FILL", "TIMING_COLUMNS", "file_format"]
