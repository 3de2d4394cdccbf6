"""Axisymmetric base states of a heavy elastic disk lifted at its centre.

Dimensionless core (:class:`Problem`), SI edge (:class:`Sheet`).
"""
from .sheet import MATERIALS, Problem, Sheet
from .lifted import NewtonError
from .state import BaseState
from .continuation import continuation, from_guess, solve, solve_fixed_radius

__version__ = "0.1.0"
__all__ = ["Sheet", "Problem", "MATERIALS", "BaseState", "NewtonError", "solve",
           "continuation", "from_guess", "solve_fixed_radius", "__version__"]
