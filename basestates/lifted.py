"""Axisymmetric Foppl-von Karman state of the lifted disk x0 < x < X.

Dimensionless equations (docs/derivation.md section 2; the paper's Eqs. 9 and 7 in
the units x = r / l_g, W = w / h, Psi = psi l_g / B):

    x (W'' + W'/x)' - Psi W' + g x^2 / 2 = F / (2 pi)          (integrated Eq. 9)
    x Psi'' + Psi' - Psi / x + 6 (1 - nu^2) W'^2 = 0           (Eq. 7)

with g = 1 (the self weight; 0 for a weightless membrane) and F = F_lift /
(rho g h l_g^2) the total force on the indenter.  Boundary conditions:

    x = x0 :  W = delta,  W' = 0,  Psi' = Psi / x0   (flat disk on the indenter,
              isotropic in-plane stress there)
    x = X  :  W = W' = W'' = 0 (flat, tangent, moment free: Eq. 14) and the
              in-plane condition of :mod:`basestates.contact`.

Discretisation: [x0, X] is mapped affinely onto s in [-1, 1] and W, Psi are
represented by their values on n Chebyshev points of the second kind.  The
unknowns are u = (W, Psi, F, X): 2n + 2 of them.  Following Driscoll & Hale
(2016), the third-order W equation is collocated on the n - 3 first-kind points
(after the resampling projection) and the second-order Psi equation on n - 2,
which with the 5 + 2 boundary rows gives a square system: no row deletion.
Newton uses the exact Jacobian: analytic for W, Psi and F, and for the free
radius X the complex-step derivative of the residual (exact to rounding).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from pathfollow import NewtonError, Tolerances, newton as _newton

from . import chebyshev as cheb
from . import contact, plate
from .sheet import Problem

__all__ = ["NewtonError", "residual", "jacobian", "newton", "plate_guess", "N_BASE_MIN",
           "N_BASE_DEFAULT", "N_BASE_MAX", "check_points"]

#: fewest Chebyshev points of a base state (5 + 2 boundary rows, 3rd-order W equation)
N_BASE_MIN = 12
#: Chebyshev points of a base state unless asked otherwise (resolves d/h <~ 40 to 1e-9)
N_BASE_DEFAULT = 96
#: most Chebyshev points of a base state: the dense Newton Jacobian is (2N + 2)^2
N_BASE_MAX = 1024


#: Newton's tolerances for a base state: a scaled update of 1e-11, the
#: rounding floor below 1e-8 (pathfollow.newton's rule)
TOLERANCES = Tolerances(tol=1e-11, floor=1e-8, max_iter=40)


@dataclass(frozen=True, eq=False)
class _Grid:
    N: int
    s: np.ndarray
    D1: np.ndarray
    D2: np.ndarray
    s3: np.ndarray
    P3: np.ndarray
    P3D1: np.ndarray
    P3D2: np.ndarray
    P3D3: np.ndarray
    s2: np.ndarray
    P2: np.ndarray
    P2D1: np.ndarray
    P2D2: np.ndarray


def check_points(N) -> None:
    """Refuse a Chebyshev count outside [N_BASE_MIN, N_BASE_MAX], saying why."""
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)):
        raise ValueError(f"N = {N!r}: the number of Chebyshev points must be an integer")
    _grid(int(N))


@lru_cache(maxsize=None)
def _grid(N: int) -> _Grid:
    if N < N_BASE_MIN:
        raise ValueError(f"N = {N}: the base state needs at least {N_BASE_MIN} Chebyshev "
                         "points")
    if N > N_BASE_MAX:
        raise ValueError(
            f"N = {N}: at most {N_BASE_MAX} Chebyshev points for a base state. The dense "
            f"Newton Jacobian has (2N + 2)^2 entries ({(2 * N + 2) ** 2 * 8 / 1e6:.0f} MB "
            "here, O(N^3) time per step) and rounding grows like N^4, while the state is "
            "resolved to 1e-10 by N ~ 96-256 for d/h up to a few hundred")
    D1, D2, D3 = cheb.diff(N, 1), cheb.diff(N, 2), cheb.diff(N, 3)
    P3, P2 = cheb.resample(N, N - 3), cheb.resample(N, N - 2)
    return _Grid(N, cheb.nodes(N), D1, D2, cheb.first_kind(N - 3), P3, P3 @ D1, P3 @ D2,
                 P3 @ D3, cheb.first_kind(N - 2), P2, P2 @ D1, P2 @ D2)


def _unpack(u, problem, N, X_fixed):
    """Grid, fields, F, X, the map factor c = 2/(X - x0) and the collocation points."""
    G = _grid(N)
    W, Psi, F = u[:N], u[N:2 * N], u[2 * N]
    X = u[2 * N + 1] if X_fixed is None else X_fixed
    x0 = problem.x0
    x3 = x0 + (X - x0) * (G.s3 + 1.0) / 2.0
    x2 = x0 + (X - x0) * (G.s2 + 1.0) / 2.0
    return G, W, Psi, F, X, 2.0 / (X - x0), x3, x2


def residual(u, problem: Problem, delta: float, N: int, X_fixed=None):
    """Residual of the collocation system (length 2n + 2, or 2n + 1 with a fixed X).

    With ``X_fixed`` the radius is given (no free boundary) and the moment-free
    row W''(X) = 0 is dropped: 2n + 1 unknowns (W, Psi, F).
    """
    G, W, Psi, F, X, c, x3, x2 = _unpack(u, problem, N, X_fixed)
    x0 = problem.x0
    dW3 = c * (G.P3D1 @ W)
    rW = (x3 * c ** 3 * (G.P3D3 @ W) + c ** 2 * (G.P3D2 @ W) - dW3 / x3
          - (G.P3 @ Psi) * dW3 + problem.gravity * x3 ** 2 / 2.0 - F / (2.0 * math.pi))
    bW = [W[0] - delta, G.D1[0] @ W, W[-1], G.D1[-1] @ W]
    if X_fixed is None:
        bW.append(G.D2[-1] @ W)
    dW2 = c * (G.P2D1 @ W)
    rP = (x2 * c ** 2 * (G.P2D2 @ Psi) + c * (G.P2D1 @ Psi) - (G.P2 @ Psi) / x2
          + 0.5 * problem.kappa * dW2 ** 2)
    hoop, _, _ = contact.outer_hoop(problem, X, Psi[-1])
    bP = [c * (G.D1[0] @ Psi) - Psi[0] / x0, c * (G.D1[-1] @ Psi) - hoop]
    return np.concatenate([rW, np.array(bW), rP, np.array(bP)])


def jacobian(u, problem: Problem, delta: float, N: int, X_fixed=None):
    """Exact Jacobian of :func:`residual` with respect to u."""
    G, W, Psi, F, X, c, x3, x2 = _unpack(u, problem, N, X_fixed)
    free = X_fixed is None
    x0 = problem.x0
    nb = 5 if free else 4
    m = len(u)
    J = np.zeros((m, m))
    r0, r1 = 0, N - 3
    dW3 = c * (G.P3D1 @ W)
    J[r0:r1, :N] = (x3[:, None] * c ** 3 * G.P3D3 + c ** 2 * G.P3D2
                    - (c / x3)[:, None] * G.P3D1 - c * (G.P3 @ Psi)[:, None] * G.P3D1)
    J[r0:r1, N:2 * N] = -dW3[:, None] * G.P3
    J[r0:r1, 2 * N] = -1.0 / (2.0 * math.pi)
    b = r1
    J[b, 0] = 1.0
    J[b + 1, :N] = G.D1[0]
    J[b + 2, N - 1] = 1.0
    J[b + 3, :N] = G.D1[-1]
    if free:
        J[b + 4, :N] = G.D2[-1]
    p0 = b + nb
    p1 = p0 + N - 2
    dW2 = c * (G.P2D1 @ W)
    J[p0:p1, :N] = problem.kappa * (dW2 * c)[:, None] * G.P2D1
    J[p0:p1, N:2 * N] = (x2[:, None] * c ** 2 * G.P2D2 + c * G.P2D1
                         - (1.0 / x2)[:, None] * G.P2)
    _, alpha, _ = contact.outer_hoop(problem, X, Psi[-1])
    J[p1, N:2 * N] = c * G.D1[0]
    J[p1, N] -= 1.0 / x0
    J[p1 + 1, N:2 * N] = c * G.D1[-1]
    J[p1 + 1, 2 * N - 1] -= alpha
    if free:
        h = 1e-30
        uc = u.astype(complex)
        uc[-1] += 1j * h
        J[:, -1] = residual(uc, problem, delta, N).imag / h
    return J


def newton(u0, problem: Problem, delta: float, N: int, *, X_fixed=None,
           tolerances: Tolerances = TOLERANCES):
    """The collocation system solved by ``pathfollow.newton`` (damped, chord steps).

    The Jacobian's LU factors are reused while the full step contracts the
    residual at least tenfold (a chord step, the common case from a
    continuation predictor), a step whose residual does not decrease is
    halved, and an iterate with X <= x0 (or beyond the sheet's edge, where
    the residual refuses it) is shortened.  Convergence is pathfollow's one
    rule on the update, scaled by max(1, max |u|), with ``tolerances``.
    Returns the :class:`pathfollow.NewtonResult`; raises
    :class:`pathfollow.NewtonError` with what was tried.
    """
    free = X_fixed is None
    res = _newton(lambda u: residual(u, problem, delta, N, X_fixed),
                  lambda u: jacobian(u, problem, delta, N, X_fixed), u0, tolerances,
                  chord=True, damping=True, equilibrate=False,
                  admissible=(lambda u: u[-1] > problem.x0) if free else None,
                  what=f"for delta = d/h = {delta:g}, N = {N}, {problem}",
                  remedy="Tried a damped Newton step from the given guess. Remedies: "
                         "continue in d from a converged neighbour (basestates.branch), take "
                         "smaller continuation steps, or raise N.")
    return res


def plate_guess(problem: Problem, delta: float, N: int, X_fixed=None):
    """Initial guess from the linear plate (Eqs. 15-17, :mod:`basestates.plate`)."""
    X = plate.radius(problem.x0, delta) if X_fixed is None else X_fixed
    W = plate.deflection(delta, cheb.to_interval(cheb.nodes(N), problem.x0, X), problem.x0, X)
    Psi = np.zeros(N)
    F = plate.force(problem.x0, delta)
    return np.concatenate([W, Psi, [F, X] if X_fixed is None else [F]])
