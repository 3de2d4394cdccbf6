"""The points of a scan, in order, and their continuation runs.

Points are ordered as ``itertools.product`` of the grid values, the last key
varying fastest.  Continuation (each point starting from its predecessor's
threshold) follows that fastest axis in runs ("chains") of at most ``chain``
points: each line of the grid along the last key is cut into
``ceil(n / chain)`` contiguous runs of near-equal length
(``numpy.array_split``).  A run's first point starts afresh, the others from
their predecessor.  Runs, not points, are what MPI ranks share out.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, fields, replace

import numpy as np

from basestates import Problem, Sheet

__all__ = ["Point", "grid_points", "grid_values", "MAX_POINTS", "PROBLEM_KEYS", "SHEET_KEYS",
           "DEFAULT_CHAIN"]

#: dimensionless groups a Problem scan may vary
PROBLEM_KEYS = ("tau", "A", "nu", "x0")
#: SI parameters a Sheet scan may vary
SHEET_KEYS = tuple(f.name for f in fields(Sheet))
#: the longest continuation run
DEFAULT_CHAIN = 4
#: the most points of one scan (a request's cost is refused before computing)
MAX_POINTS = 100_000


@dataclass(frozen=True)
class Point:
    """One point of the scan.

    Attributes
    ----------
    index : int          position in scan order
    values : tuple of (key, float)  the scanned parameters
    problem : Problem    the dimensionless problem of the point
    sheet : Sheet or None  the SI sheet (sheet scans)
    chain : int          the continuation run it belongs to
    previous : int or None  index of its predecessor in that run
    """

    index: int
    values: tuple
    problem: Problem
    sheet: Sheet | None
    chain: int
    previous: int | None

    @property
    def key(self) -> tuple:
        return tuple(v for _, v in self.values)


def grid_values(grid: dict, sheet: Sheet | None) -> tuple:
    """Validated (key, tuple of floats) pairs, in the grid's key order."""
    kind = "problem" if sheet is None else "sheet"
    allowed = PROBLEM_KEYS if sheet is None else SHEET_KEYS
    if not isinstance(grid, dict):
        raise TypeError("grid must be a dict {parameter: sequence of values}")
    out = []
    for key, values in grid.items():
        if key not in allowed:
            other = ("; pass sheet= to scan the SI parameters " + ", ".join(SHEET_KEYS)
                     if kind == "problem" else
                     "; with a sheet scan its SI parameters (tau follows from mu, a, h)")
            raise ValueError(f"grid key {key!r}: a {kind} scan varies {', '.join(allowed)}"
                             + other)
        if isinstance(values, (str, bytes)):
            raise ValueError(f"grid[{key!r}] = {values!r}: give a sequence of numbers")
        try:
            vals = tuple(float(v) for v in np.atleast_1d(np.asarray(values, dtype=float)))
        except (TypeError, ValueError):
            raise ValueError(f"grid[{key!r}] = {values!r}: give a sequence of numbers") \
                from None
        if not vals:
            raise ValueError(f"grid[{key!r}] is empty")
        if any(math.isnan(v) for v in vals):
            raise ValueError(f"grid[{key!r}] contains NaN")
        if len(set(vals)) != len(vals):
            raise ValueError(f"grid[{key!r}] = {vals}: repeated values")
        out.append((key, vals))
    return tuple(out)


def _point_problem(base: Problem, sheet: Sheet | None, values: dict):
    if sheet is None:
        return replace(base, **values), None
    s = replace(sheet, **values)
    p = s.problem(outer=base.outer, slip=base.slip)
    return (replace(p, gravity=base.gravity) if base.gravity != p.gravity else p), s


def grid_points(base: Problem | None, grid: dict, sheet: Sheet | None = None,
                chain: int = DEFAULT_CHAIN) -> tuple:
    """The scan's points in order, with their continuation runs.

    Parameters
    ----------
    base : Problem        fixed groups (with a sheet only ``outer`` and
                          ``gravity`` are used; None means Problem())
    grid : dict           key -> sequence of values (last key fastest)
    sheet : Sheet, optional  scan SI parameters: each point's problem is
                          ``dataclasses.replace(sheet, **point).problem()``
    chain : int           longest continuation run, >= 1

    Raises ValueError naming the parameter (and the point) on bad input.
    """
    if isinstance(chain, bool) or not (isinstance(chain, (int, np.integer)) and chain >= 1):
        raise ValueError(f"chain = {chain!r}: the continuation run length must be an "
                         "integer >= 1 (1 = no continuation)")
    base = Problem() if base is None else base
    items = grid_values(grid, sheet)
    size = math.prod(len(v) for _, v in items)
    if size > MAX_POINTS:
        raise ValueError(f"the grid has {size} points ({' x '.join(str(len(v)) for _, v in items)}"
                         f"): at most {MAX_POINTS} in one scan (at ~0.2 s a point, "
                         f"{MAX_POINTS * 0.2 / 3600:.0f} h on one core); split the scan")
    keys = [k for k, _ in items]
    line = len(items[-1][1]) if items else 1
    runs = np.array_split(np.arange(line), math.ceil(line / chain))
    run_of = {int(pos): (r, int(run[0])) for r, run in enumerate(runs) for pos in run}
    points = []
    for i, combo in enumerate(itertools.product(*(v for _, v in items))):
        values = dict(zip(keys, combo))
        try:
            problem, s = _point_problem(base, sheet, values)
        except ValueError as exc:
            at = ", ".join(f"{k} = {v:g}" for k, v in values.items())
            raise ValueError(f"grid point {at}: {exc}") from None
        j, pos = divmod(i, line)            # line number, position in the line
        run, start = run_of[pos]
        points.append(Point(index=i, values=tuple(values.items()), problem=problem,
                            sheet=s, chain=j * len(runs) + run,
                            previous=i - 1 if pos > start else None))
    return tuple(points)
