"""Path following below the physics: the one Newton corrector, the one
bracketed root solve, and continuation with events and branch switching.

Problem-agnostic (the packages give residuals, Jacobians and correctors):
``linalg`` (equilibrated LU factors, kept for the tangent, Broyden's
updates on them, bordered factors and preconditioned GMRES), ``nonlinear``
(Newton's method with one convergence rule and one result type), ``roots``
(bisection on a sign, then Brent), ``continuation`` (natural and
pseudo-arclength continuation, events, branch switching).
Imports nothing of the physics packages (tests/test_layout.py).
"""
from .linalg import Bordered, Broyden, Factors, SingularMatrix, preconditioned_solve
from .nonlinear import NewtonError, NewtonResult, Tolerances, newton
from .roots import (NoRoot, Root, ScalarRoot, bracketed_root, narrow, quadratic_enough,
                    safeguard, safeguarded_newton)
from .continuation import (Crossings, Found, Path, Point, Projection, SignChange, Stop,
                           arclength, bordered, lagrange_weights, natural, natural_path,
                           secant, switch, tangent)

__all__ = ["Factors", "Broyden", "Bordered", "SingularMatrix", "preconditioned_solve",
           "NewtonError", "NewtonResult", "Tolerances", "newton", "Root", "bracketed_root",
           "narrow", "safeguard", "quadratic_enough", "safeguarded_newton", "ScalarRoot",
           "NoRoot", "Point", "natural", "natural_path", "Projection", "Path", "arclength",
           "bordered", "secant", "switch", "tangent", "Crossings", "Stop", "SignChange",
           "Found", "lagrange_weights"]
