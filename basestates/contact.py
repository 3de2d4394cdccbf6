"""The planar frictional solution in the contact region X < x < A.

Under complete slip the substrate exerts the Coulomb traction mu rho g h on the
sheet, pointing outward (it resists the inward slip).  The axisymmetric in-plane
balance (paper Eq. 25 / S40) with sigma_rr(a) = 0 (S42) is solved in closed
form (S45-S46).  In the units of docs/derivation.md section 1 (stress
B / (h l_g^2), length l_g)
the friction body force is tau / A per unit length and

    sigma_rr = P - Q / x^2 - (2 + nu) tau x / (3 A)
    sigma_tt = P + Q / x^2 - (1 + 2 nu) tau x / (3 A).

The particular part follows from u_r proportional to r^2 (plane-stress Hooke's
law); P, Q are fixed by sigma_rr(A) = 0 and sigma_rr(X) = S, the radial stress
that the lifted disk delivers at the detachment line.  Continuity of traction
and of u_r (hence of the hoop strain) makes sigma_tt continuous too, which
gives the exact Robin condition on the Airy function Psi of the lifted disk,
q = (X / A)^2 (docs/derivation.md section 3):

    Psi'(X) = -(1 + q)/(1 - q) [S - (2 + nu) tau (1 - X/A) / 3]
              + tau [(2 + nu) - (1 + 2 nu) X / A] / 3,          S = Psi(X)/X.

The paper's own Sec. IV analysis replaces it by the clamped edge u_r(R) = 0,
i.e. sigma_tt = nu sigma_rr, Psi'(X) = nu Psi(X) / X (Eq. 22).

Every function accepts a complex X so that the lifted-disk Jacobian can take
its X column by complex-step differentiation.
"""
from __future__ import annotations

import math

import numpy as np

from .sheet import Problem

from . import slipfront

__all__ = ["robin", "coefficients", "stresses", "radial_displacement", "LiftOff",
           "outer_hoop", "slip_front", "check_contact"]


class LiftOff(ValueError):
    """The detachment radius reached the sheet edge: no contact region is left."""


def _ratio(X, A):
    """X / A, with X / inf = 0 for real or complex X."""
    return 0.0 * X if math.isinf(A) else X / A


def check_contact(problem: Problem, X) -> None:
    """Raise :class:`LiftOff` when the detachment radius X reaches the sheet edge A."""
    if problem.outer != "clamped" and np.any(np.real(_ratio(X, problem.A)) >= 1.0):
        raise LiftOff(
            f"detachment radius X = {np.real(X):.4g} l_g reached the sheet radius "
            f"A = {problem.A:.4g} l_g: the whole sheet lifts off, there is no contact "
            "region. Lower d or use a larger sheet.")


def robin(problem: Problem, X):
    """Coefficients (alpha, beta) of the outer condition Psi'(X) = alpha Psi(X) + beta."""
    nu, tau = problem.nu, problem.tau
    if problem.outer == "clamped":
        return nu / X, 0.0 * X
    check_contact(problem, X)
    r = _ratio(X, problem.A)
    q = r * r
    g = (1.0 + q) / (1.0 - q)
    alpha = -g / X
    beta = (g * (2.0 + nu) * tau * (1.0 - r) / 3.0
            + tau * ((2.0 + nu) - (1.0 + 2.0 * nu) * r) / 3.0)
    return alpha, beta


def slip_front(problem: Problem, X, S):
    """x* = r* / l_g, the front of the sliding zone (inf when the whole sheet
    slides: complete slip asked for, no friction per unit area, or x* >= A)."""
    if problem.outer == "clamped" or problem.slip == "complete" or problem.friction == 0.0:
        return math.inf
    x_star = slipfront.front_ratio(problem, X, S) * X
    return math.inf if np.real(x_star) >= problem.A else x_star


def outer_hoop(problem: Problem, X, Psi_X):
    """The in-plane condition at the detachment line: sigma_tt(X) = Psi'(X) as a
    function of Psi(X) = X sigma_rr(X), and its derivative in Psi(X).

    Clamped or complete slip: the linear Robin condition :func:`robin`;
    partial slip with its front inside the sheet: :mod:`basestates.slipfront`
    (nonlinear through the front x*).  Returns (sigma_tt(X), d / d Psi(X), x*).
    """
    check_contact(problem, X)
    x_star = slip_front(problem, X, Psi_X / X)
    if np.isinf(np.real(x_star)):
        alpha, beta = robin(problem, X)
        return alpha * Psi_X + beta, alpha, math.inf
    stt, d = slipfront.front_hoop(problem, X, Psi_X / X, x_star / X)
    return stt, d / X, x_star


def coefficients(problem: Problem, X: float, S: float):
    """(P, Q) of the contact-region solution with sigma_rr(X) = S, sigma_rr(A) = 0."""
    nu, tau, A = problem.nu, problem.tau, problem.A
    r = _ratio(X, A)
    s_tilde = S - (2.0 + nu) * tau * (1.0 - r) / 3.0
    q = r * r
    Q = -s_tilde * X * X / (1.0 - q)
    P = (2.0 + nu) * tau / 3.0 - s_tilde * q / (1.0 - q)
    return P, Q


def stresses(problem: Problem, X: float, S: float, x):
    """sigma_rr, sigma_tt (units B / (h l_g^2)) at ``x`` in the contact region
    (zero in the stuck zone x >= x* of partial slip)."""
    if problem.outer == "clamped":
        raise ValueError("outer = 'clamped' has no contact-region solution: it replaces "
                         "the contact region by a fixed edge u_r(R) = 0")
    x = np.asarray(x, dtype=float)
    nu = problem.nu
    x_star = slip_front(problem, X, S)
    if math.isinf(x_star):
        P, Q = coefficients(problem, X, S)
    else:                                   # sliding zone; stuck (unstressed) beyond x*
        P, Q = slipfront.zone_coefficients(problem, x_star)
    body = problem.friction * x / 3.0
    srr = P - Q / x ** 2 - (2.0 + nu) * body
    stt = P + Q / x ** 2 - (1.0 + 2.0 * nu) * body
    stuck = x >= x_star
    return np.where(stuck, 0.0, srr), np.where(stuck, 0.0, stt)


def radial_displacement(problem: Problem, x, sigma_rr, sigma_tt):
    """u_r l_g / h^2 = x (sigma_tt - nu sigma_rr) / (12 (1 - nu^2)).

    The hoop strain is u_r / r = (sigma_tt - nu sigma_rr) / E in any region, so
    this holds in the lifted disk and the contact region alike.
    """
    return np.asarray(x) * (np.asarray(sigma_tt) - problem.nu * np.asarray(sigma_rr)) / problem.kappa
