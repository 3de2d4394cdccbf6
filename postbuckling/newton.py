"""The corrector of the 2-D solver: ``pathfollow``'s Newton on the discrete
FvK equations, at fixed delta or with delta free and one bordering row.

Plain Newton at fixed delta (:func:`solve`), or with delta an unknown and one
extra linear row (:func:`solve_bordered`: pseudo-arclength, or an amplitude
constraint at branch switching), through ``pathfollow.newton`` and
``pathfollow.bordered``: LU after row and column equilibration, kept while
it serves (``settle``, ``BROYDEN``; on grids of :data:`KRYLOV_SIZE`
unknowns and more, every step on kept factors is GMRES on the current
Jacobian preconditioned by them, the Jacobian applied as the complex-step
derivative of the residual, :func:`jvp`), convergence by pathfollow's one
rule on the update,
block by block relative to each block's size (the residual of collocated
fourth derivatives is rounding-dominated and is only reported).  A
converged state whose detachment line lies outside the annulus x0 < R < A
is not a state of this model: :class:`basestates.contact.LiftOff` when it
reached the edge (the whole sheet lifts off), a NewtonError otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from basestates.contact import LiftOff
from pathfollow import NewtonError, Point, Tolerances, bordered, newton
from pathfollow import tangent as pathfollow_tangent

from .fvk import Discretisation, jacobian, residual

__all__ = ["NewtonError", "LiftOff", "tangent", "Solution", "solve", "solve_bordered",
           "in_annulus", "jvp", "krylov", "unknown_sizes", "STAGNATION", "KRYLOV_SIZE"]

#: updates below this (relative) that no longer shrink threefold are rounding
#: noise (the fourth derivatives' rounding grows as n^8)
STAGNATION = 1e-7


@dataclass(frozen=True)
class Solution:
    """A converged state: the unknowns q at the lift delta, Newton's
    iterations, its residual (max norm) and the Jacobian dG/dq at the
    iterate before q (None when Newton's last Jacobian is older, after its
    settled chord steps: assemble it at q where it is needed)."""
    q: np.ndarray
    delta: float
    iterations: int
    residual: float
    jacobian: np.ndarray


def _tolerances(tol, max_iter) -> Tolerances:
    return Tolerances(tol=tol, floor=max(STAGNATION, tol), max_iter=max_iter)


def unknown_sizes(disc, q):
    """Per-unknown scale: each field block's max modulus (at least 1)."""
    out = np.empty(disc.size)
    start = 0
    for n in disc.sizes:
        out[start:start + n] = max(1.0, float(np.abs(q[start:start + n]).max()))
        start += n
    return out


def delta_column(disc) -> np.ndarray:
    """dG/d delta: G depends on delta only through the rows W(x0) - delta."""
    g = np.zeros(disc.size)
    g[disc.delta_rows] = -1.0
    return g


def _last_jacobian(result):
    """Newton's last Jacobian if it was taken at the iterate before x (None
    when it is older, or none was assembled: started on given factors)."""
    return result.jacobian if result.jacobian_age <= 1 else None


def in_annulus(disc, q) -> bool:
    """The detachment line of q lies in the annulus x0 < R < A (the model's
    domain; :func:`_accepted` refuses a converged state outside it)."""
    R, pr = disc.unpack(q).R, disc.problem
    return bool(np.all((R > pr.x0) & (R < pr.A)))


def _accepted(disc, q, delta, iterations, res, J) -> Solution:
    """The Solution of a converged Newton, if its detachment line lies in the annulus."""
    pr, R = disc.problem, disc.unpack(q).R
    if np.any(R >= pr.A):
        raise LiftOff(f"near d/h = {delta:.6g} the converged detachment line reaches the "
                      f"sheet's edge (a/l_g = {pr.A:g}): the whole sheet lifts off (Type II, "
                      "beyond stage 1); give a larger --a-over-lg or a smaller lift")
    if np.any(R <= pr.x0):
        raise NewtonError(f"near d/h = {delta:.6g} Newton converged to a detachment line "
                          f"inside the punch (R <= x0 = {pr.x0:g}): not a state of the model; "
                          "reduce the step or raise the resolution")
    return Solution(q, float(delta), iterations, float(res), J)


_REMEDY = "reduce the step or raise the resolution"
#: below this scaled update Newton keeps its LU factors while the chord steps
#: shrink tenfold (pathfollow.newton's ``settle``)
SETTLE = 1e-3
#: and adds up to this many Broyden updates to them (pathfollow.Broyden): the
#: Jacobian's near-null Airy mode carries rounding of its size, so a chord
#: step on it stalls where one secant corrects it (docs/postbuckling.md
#: section 5, "Reproducibility")
BROYDEN = 4


#: from this many unknowns on, a step on kept LU factors is GMRES on the
#: current Jacobian preconditioned by them (pathfollow.newton's ``jvp``):
#: there the dense assembly and LU (17 s and 35 s at 12,560 unknowns, the
#: m = 7 branch's grid at 29.5 h) dwarf a GMRES iteration (0.015 s for the
#: product, 0.05 s for the solve), and factors half a lift old bring the
#: preconditioned residual to 1e-10 in about 7 iterations.  Below it, plain
#: LU steps (the default grids: the README's numbers are theirs)
KRYLOV_SIZE = 4000
#: the complex step of :func:`jvp` (any size below the rounding of a real
#: perturbation: the derivative is exact to rounding, no cancellation)
JVP_STEP = 1e-30


def jvp(disc: Discretisation, q, delta: float, v) -> np.ndarray:
    """J v = dG/dq v at (q, delta): the complex-step derivative
    Im G(q + i h v) / h, exact to rounding for the analytic residual (the
    same arithmetic as :func:`postbuckling.fvk.jacobian`'s R columns)."""
    v = np.asarray(v, dtype=float)
    return residual(disc, np.asarray(q, dtype=float) + 1j * JVP_STEP * v, delta).imag / JVP_STEP


def krylov(disc: Discretisation) -> bool:
    """Whether Newton on this grid takes GMRES steps on kept factors
    (:data:`KRYLOV_SIZE`)."""
    return disc.size >= KRYLOV_SIZE


def solve(disc: Discretisation, q0, delta: float, tol: float = 1e-10,
          max_iter: int = 12, factors=None) -> Solution:
    """Newton at fixed delta from q0 (``factors``: the LU factors of a
    Jacobian near q0 to start on, ``pathfollow.newton``'s; on a grid of
    :data:`KRYLOV_SIZE` unknowns or more they precondition GMRES)."""
    r = newton(lambda q: residual(disc, q, delta), lambda q: jacobian(disc, q, delta), q0,
               _tolerances(tol, max_iter), scale=lambda q: unknown_sizes(disc, q), settle=SETTLE,
               broyden=BROYDEN, factors=factors,
               jvp=(lambda q, v: jvp(disc, q, delta, v)) if krylov(disc) else None,
               what=f"near d/h = {delta:.6g}", remedy=_REMEDY)
    return _accepted(disc, r.x, delta, r.iterations, r.residual, _last_jacobian(r))


def corrector(disc: Discretisation, tol: float = 1e-10, max_iter: int = 12):
    """The bordered corrector of ``pathfollow`` for this discretisation:
    ``correct(q, delta, row_q, row_delta, target, factors=None) ->
    pathfollow.Point`` whose ``result`` is the :class:`Solution`;
    ``factors``: those of a Jacobian dG/dq near q, to start on (used on a
    grid of :data:`KRYLOV_SIZE` unknowns or more, ignored below it)."""
    raw = bordered(lambda q, d: residual(disc, q, d), lambda q, d: jacobian(disc, q, d),
                   lambda q, d: delta_column(disc), _tolerances(tol, max_iter),
                   scale=lambda q: unknown_sizes(disc, q), settle=SETTLE, broyden=BROYDEN,
                   jvp=(lambda q, d, v: jvp(disc, q, d, v)) if krylov(disc) else None,
                   what="(continuation step)", remedy=_REMEDY)

    def correct(q, delta, row_q, row_delta, target, factors=None) -> Point:
        p = raw(q, delta, row_q, row_delta, target,
                factors=factors if krylov(disc) else None)
        n, J = disc.size, _last_jacobian(p.result)
        sol = _accepted(disc, p.x, p.p, p.result.iterations, p.result.residual,
                        None if J is None else J[:n, :n])
        return Point(sol.delta, sol.q, sol)
    return correct


def solve_bordered(disc: Discretisation, q0, delta0: float, row, row_delta: float,
                   target: float, tol: float = 1e-10, max_iter: int = 12) -> Solution:
    """Newton on G(q, delta) = 0 and row . q + row_delta delta = target
    (delta free: pseudo-arclength, or an amplitude constraint)."""
    return corrector(disc, tol, max_iter)(q0, delta0, row, row_delta, target).result


def tangent(disc: Discretisation, sol: Solution) -> np.ndarray:
    """dq/d delta at a converged solution: J dq = -dG/d delta = e (the rows
    W(x0) - delta)."""
    J = sol.jacobian if sol.jacobian is not None else jacobian(disc, sol.q, sol.delta)
    return pathfollow_tangent(J, delta_column(disc))
