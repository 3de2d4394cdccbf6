"""Axisymmetric base states of a heavy elastic disk lifted at its centre.

Dimensionless core (:class:`Problem`), SI edge (:class:`Sheet`).  Modules:
``sheet`` (parameters), ``chebyshev`` (collocation core), ``lifted`` (the FvK
system of the lifted disk and its Newton solve), ``contact`` (the frictional
contact region and the Robin condition), ``slipfront`` (partial slip: the
stuck zone beyond the free front r*), ``continuation`` (the loading branch and
the slip onset d*), ``state`` (the result), ``paper`` (the paper's reference numbers),
``arguments`` (the problem options of every command line), ``cli``
(``python -m basestates``).  The machinery without physics (files, JSON,
options, BLAS threads) is the package ``harness`` below it.
"""
from .sheet import MATERIALS, Problem, Sheet
from .lifted import N_BASE_DEFAULT, N_BASE_MAX, N_BASE_MIN, NewtonError
from .state import BaseState, RadialProfile
from .continuation import branch, slip_onset, solve, solve_fixed_radius

__version__ = "0.1.0"
__all__ = ["Sheet", "Problem", "MATERIALS", "BaseState", "RadialProfile", "NewtonError",
           "solve", "branch", "solve_fixed_radius", "slip_onset", "N_BASE_DEFAULT",
           "N_BASE_MIN", "N_BASE_MAX",
           "__version__"]
