"""Newton's method on the discrete equations, with an optional bordering row.

The corrector of every continuation step: plain Newton at fixed delta, or
with delta an unknown and one extra linear row (pseudo-arclength, or an
amplitude constraint at branch switching).  Convergence is judged on the
update, block by block relative to each block's size (the residual of
collocated fourth derivatives is rounding-dominated and is only reported).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .fvk import Discretisation, jacobian, residual

__all__ = ["NewtonError", "LiftOff", "tangent", "Solution", "solve", "solve_bordered"]


class NewtonError(RuntimeError):
    """Newton's method did not converge (the message says how far it got)."""


class LiftOff(NewtonError):
    """The detachment line reached the sheet's edge: the whole sheet lifts off."""


@dataclass(frozen=True)
class Solution:
    q: np.ndarray
    delta: float
    iterations: int
    residual: float
    jacobian: np.ndarray


def _lu_solve(K, rhs):
    """Solve K x = rhs by LU after row and column equilibration (the
    collocation rows of fourth derivatives and the Airy unknowns differ by
    ten orders of magnitude; equilibration gains four to five of them)."""
    r = 1.0 / np.abs(K).max(axis=1)
    Ks = K * r[:, None]
    c = 1.0 / np.abs(Ks).max(axis=0)
    x = sla.lu_solve(sla.lu_factor(Ks * c[None, :], check_finite=False), r * rhs,
                     check_finite=False)
    return c * x


def _outside(disc, q) -> bool:
    """The detachment line has left the annulus x0 < R < A."""
    R = disc.unpack(q).R
    return bool(np.any(R >= disc.problem.A) or np.any(R <= disc.problem.x0))


def _failure(disc, q, delta, what) -> NewtonError:
    """The error of a failed solve; LiftOff when it ended beyond the edge."""
    pr = disc.problem
    if np.any(disc.unpack(q).R >= pr.A):
        return LiftOff(f"near d/h = {delta:.6g} the detachment line reaches the sheet's edge "
                       f"(a/l_g = {pr.A:g}): the whole sheet lifts off (Type II, beyond "
                       "stage 1); give a larger --a-over-lg or a smaller lift")
    return NewtonError(what)


def _scale(disc, q):
    """Per-unknown scale: each field block's max modulus (at least 1)."""
    out = np.empty(disc.size)
    start = 0
    for n in disc.sizes:
        out[start:start + n] = max(1.0, float(np.abs(q[start:start + n]).max()))
        start += n
    return out


#: updates below this (relative) that no longer shrink are rounding noise
STAGNATION = 1e-7


def _converged(dx, scale, tol, previous):
    """Below tol, or at the rounding floor (below STAGNATION and no longer
    shrinking by a factor 3, as the fourth derivatives' rounding grows as n^8)."""
    size = float(np.max(np.abs(dx) / scale))
    return size < tol or (size < STAGNATION and size > previous / 3), size


def _iterate(disc, q0, delta0, border, tol, max_iter):
    """Newton on G(q, delta) = 0, with delta fixed (border None) or free with
    the extra row border = (row, row_delta, target):
    row . q + row_delta delta = target.  G depends on delta only through the
    rows W(x0) - delta, so dG/d delta = -1 there."""
    q = np.array(q0, dtype=float)
    delta = float(delta0)
    scale = _scale(disc, q)
    if border is not None:
        row, row_delta, target = border
        scale = np.append(scale, max(1.0, abs(delta)))
        g_delta = np.zeros(disc.size)
        g_delta[disc.delta_rows] = -1.0
    previous = np.inf
    for it in range(1, max_iter + 1):
        G = residual(disc, q, delta)
        J = jacobian(disc, q, delta)
        if border is None:
            dz = _lu_solve(J, -G)
        else:
            K = np.block([[J, g_delta[:, None]],
                          [np.asarray(row)[None, :], np.array([[row_delta]])]])
            dz = _lu_solve(K, -np.append(G, row @ q + row_delta * delta - target))
        if not np.all(np.isfinite(dz)):
            break
        q = q + dz[:disc.size]
        if border is not None:
            delta = delta + dz[-1]
        done, previous = _converged(dz, scale, tol, previous)
        if done:
            if _outside(disc, q):
                break
            G = residual(disc, q, delta)
            return Solution(q, float(delta), it, float(np.abs(G).max()), J)
    what = "Newton" if border is None else "Newton (continuation step)"
    raise _failure(disc, q, delta, f"{what} did not converge near d/h = {delta:.6g} in "
                   f"{max_iter} iterations (last update {previous:.2e} of the unknowns' "
                   "size): reduce the step or raise the resolution")


def solve(disc: Discretisation, q0, delta: float, tol: float = 1e-10,
          max_iter: int = 12) -> Solution:
    """Newton at fixed delta from q0."""
    return _iterate(disc, q0, delta, None, tol, max_iter)


def tangent(disc: Discretisation, sol: Solution) -> np.ndarray:
    """dq/d delta at a converged solution: J dq = -dG/d delta = e (the rows
    W(x0) - delta)."""
    e = np.zeros(disc.size)
    e[disc.delta_rows] = 1.0
    return _lu_solve(sol.jacobian, e)


def solve_bordered(disc: Discretisation, q0, delta0: float, row, row_delta: float,
                   target: float, tol: float = 1e-10, max_iter: int = 12) -> Solution:
    """Newton on G(q, delta) = 0 and row . q + row_delta delta = target
    (delta free: pseudo-arclength, or an amplitude constraint)."""
    return _iterate(disc, q0, delta0, (row, row_delta, target), tol, max_iter)
