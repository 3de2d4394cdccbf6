"""Exact derivatives of lambda_min(delta, m): eigenvalue perturbation and complex step.

For a simple eigenvalue lambda of the reduced pencil lhs y = lambda rhs y
(:mod:`stability.operator`) with left vector w, w^H lhs = lambda w^H rhs, a
change of the pencil moves it by (first-order perturbation)

    d lambda = w^H (d lhs - lambda d rhs) y / (w^H rhs y).

The pencil's derivatives are complex-step derivatives, exact to rounding:
the assembly is holomorphic in m and in the base fields (complex input is
carried through; the SVD null spaces are continued holomorphically,
:func:`stability.operator._null`), so d lhs = Im lhs(p + i h dp) / h with
h = 1e-30 and no cancellation.

* In m: d lambda / d m along dm = 1 (the operator is analytic in m:
  docs/derivation.md section 4).
* In delta: the base state U = (W, Psi, F, X) solves R(U; delta) = 0, whose
  only delta-dependence is the row W(x0) - delta (basestates.lifted), so the
  tangent is one solve with the Newton Jacobian, J dU/d delta = e_k, and
  d lambda / d delta is the directional derivative of the pencil along
  dU / d delta (the map x = x0 + (X - x0)(s + 1)/2 and the fields at the
  collocation points are evaluated at the complex U + i h dU).
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

import pathfollow
from basestates import contact
from basestates.state import lifted_fields, line_reaction
from basestates.lifted import jacobian
from .operator import pencil

__all__ = ["H_STEP", "SteppedState", "tangent", "pencil_derivative", "left_vector",
           "eigenvalue_derivative"]

#: the complex step: far below rounding, so Im f(p + i h dp) / h is exact
H_STEP = 1e-30


class SteppedState:
    """The base fields of U + i h dU (a complex BaseFields, see stability.profile).

    Parameters
    ----------
    state : basestates.BaseState
    dU : array, a direction in the Newton unknowns (W, Psi, F, X)
    h : float, the complex step
    """

    def __init__(self, state, dU, h: float = H_STEP):
        N = state.N
        u = state.vector + 1j * h * np.asarray(dU)
        self.N = N
        self.W, self.Psi, self.X = u[:N], u[N:2 * N], u[2 * N + 1]
        self.x_in = state.problem.x0
        self.x_out = self.X
        self.nu = state.problem.nu
        self.A = state.problem.A
        # partial slip: the front moves with the stepped sigma_rr(X) (complex x*)
        self.slip_front = contact.slip_front(state.problem, self.X, self.Psi[-1] / self.X)
        self.friction = state.problem.friction
        self.line_reaction = line_reaction(N, self.W, self.x_in, self.X)

    def sample(self, x) -> dict:
        """sigma_rr = Psi/x, sigma_tt = Psi', slope W', curvature W'' at the
        (complex) points x = x0 + (X - x0)(s + 1)/2, s real (as BaseState.lifted)."""
        d = lifted_fields(self.N, self.W, self.Psi, self.x_in, self.X, x)
        return {k: d[k] for k in ("sigma_rr", "sigma_tt", "slope", "curvature")}


def tangent(state) -> np.ndarray:
    """dU / d delta of a base state: J dU = e_k, k the row W(x0) - delta.

    R(U(delta); delta) = 0 with dR/d delta = -e_k (basestates.lifted.residual:
    the W rows are the N - 3 collocation rows, then W[0] - delta).
    """
    N = state.N
    J = jacobian(state.vector, state.problem, state.delta, N)
    dR = np.zeros(J.shape[0])
    dR[N - 3] = -1.0
    return pathfollow.tangent(J, dR, equilibrate=False)


def pencil_derivative(base, m, model: str, N: int, dU=None, dm: float = 0.0):
    """(d lhs, d rhs) of the reduced pencil along (dU, dm), by complex step.

    ``base`` a BaseState (dU a direction of its unknowns, e.g. :func:`tangent`)
    or any BaseFields when dU is None; ``dm`` the change of m.
    """
    fields = base if dU is None else SteppedState(base, dU)
    mc = m + 1j * H_STEP * dm if dm else m
    P = pencil(fields, mc, model, N)
    return np.imag(P.lhs) / H_STEP, np.imag(P.rhs) / H_STEP


def left_vector(lhs, rhs, lam: float, steps: int = 2) -> np.ndarray:
    """Left eigenvector w (w^H lhs = lam w^H rhs) by inverse iteration on the
    transposed pencil, shifted at the (converged) eigenvalue lam."""
    n = lhs.shape[0]
    A = (lhs - lam * rhs).conj().T
    scale = np.linalg.norm(A, 1)
    shift = 0.0
    while True:
        lu = sla.lu_factor(A + shift * np.eye(n), check_finite=False)
        if np.all(np.abs(np.diag(lu[0])) > 0):
            break
        shift = 1e-14 * scale if shift == 0.0 else 10 * shift
    w = np.ones(n)
    for _ in range(steps):
        w = sla.lu_solve(lu, rhs.conj().T @ w, check_finite=False)
        w /= np.linalg.norm(w)
    return w


def eigenvalue_derivative(lam, y, w, rhs, dlhs, drhs) -> float:
    """d lambda = w^H (d lhs - lambda d rhs) y / (w^H rhs y) (real part)."""
    num = np.conj(w) @ ((dlhs - lam * drhs) @ y)
    den = np.conj(w) @ (rhs @ y)
    return float(np.real(num / den))
