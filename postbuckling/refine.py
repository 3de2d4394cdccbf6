"""A state on a finer grid, and the resolution check of a reported state.

The unknowns are tensor products: Chebyshev in the patch coordinate s (the
second-kind points of each patch) times the cosine series of the sector in
theta (docs/postbuckling.md section 2).  :func:`transfer` evaluates that
interpolant on another grid of the same problem, exactly for the polynomial
x cosine content of the state, so a state of ``disc`` is a good Newton start
on a finer one.  :func:`resolution_check` re-solves a reported state there
(fixed lift) and measures what the issue's checkpoints ask for: the relative
changes of F~, of the amplitude a and of R_max (docs/postbuckling.md
section 5); :func:`regrid` does the same on any other grid (the Bloch
blocks' grid check, ``stability --branch ... --n-in ...``).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from basestates import chebyshev

from .fvk import Discretisation
from .newton import NewtonError, solve
from .observables import amplitude, contact_extremes, force
from .settings import LIMITS

__all__ = ["transfer", "finer", "ResolutionCheck", "regrid", "resolution_check", "TOLERANCES"]


def transfer(disc: Discretisation, q, fine: Discretisation, rotate: bool = False) -> np.ndarray:
    """The state q of ``disc`` on the grid of ``fine`` (same problem; fine.m
    a divisor of disc.m): W, Phi interpolated in s (Chebyshev, each patch)
    and in theta (the sector's cosine series in m theta, evaluated at the
    points of fine's sector), R in theta.  An m-fold state is m'-fold for
    every divisor m' of m, so on the sector of m' it is exact in theta.
    ``rotate``: the state turned by pi / m first (cos(k m theta) -> (-1)^k
    cos(k m theta)), so that its other mirror line, theta = pi / m, lies
    at theta = 0."""
    if fine.problem != disc.problem or disc.m % fine.m:
        raise ValueError(f"transfer: the grids must be of the same problem, the target's "
                         f"m = {fine.m} a divisor of m = {disc.m}")
    k = np.arange(disc.n_theta)
    sign = (-1.0) ** k if rotate else np.ones(disc.n_theta)
    A = disc.basis.evaluate(sign[:, None] * disc.basis.to_coefficients, fine.basis.points)
    S_in = chebyshev.interp(disc.n_in, chebyshev.nodes(fine.n_in))
    S_out = chebyshev.interp(disc.n_out, chebyshev.nodes(fine.n_out))
    return fine.pack(disc.unpack(q).resampled(A, S_in, S_out))


def finer(disc: Discretisation) -> Discretisation:
    """The check's grid: 3/2 the radial points, 4 more angular ones (within
    the Settings' limits)."""
    def up(n, name, by):
        return int(min(by(n), LIMITS[name][1]))
    return Discretisation(disc.problem, disc.m, up(disc.n_in, "n_in", lambda n: 3 * n // 2),
                          up(disc.n_out, "n_out", lambda n: 3 * n // 2),
                          up(disc.n_theta, "n_theta", lambda n: n + 4), disc.dealias)


#: the changes a resolved state keeps within (F~ and R_max relative, the
#: amplitude relative to max(a, 1e-3 h))
TOLERANCES = {"force_change": 1e-4, "amplitude_change": 1e-3, "R_max_change": 1e-4}


@dataclass(frozen=True)
class ResolutionCheck:
    """A reported state re-solved on a finer grid at the same lift.

    n_in, n_out, n_theta : the finer grid
    solved : Newton converged on it from the transferred state (False: the
        state is too far from resolved for the finer grid to recover it; the
        changes are then None)
    force_change, R_max_change : |fine / coarse - 1| of F~ and R_max
    amplitude_change : |a_fine - a| / max(a, 1e-3) of a (the cos(m theta)
        coefficient of w / h on the amplitude circle)
    """
    n_in: int
    n_out: int
    n_theta: int
    solved: bool
    force_change: float | None = None
    amplitude_change: float | None = None
    R_max_change: float | None = None

    def failed(self, tolerances: dict = TOLERANCES) -> list:
        """[(name, value, tolerance)] of the changes above their tolerance
        (every one, with value None, when the re-solve failed)."""
        return [(name, getattr(self, name), tol) for name, tol in tolerances.items()
                if not self.solved or not getattr(self, name) <= tol]

    def to_dict(self) -> dict:
        return asdict(self)


def regrid(disc: Discretisation, q, delta: float, fine: Discretisation, settings) -> tuple:
    """(solution, check): the converged state q of ``disc`` re-solved on the
    grid ``fine`` at the same lift (Newton from :func:`transfer`), and the
    :class:`ResolutionCheck` of F~, a and R_max between the two grids;
    ``fine`` may be coarser in any direction.  ``solution`` is None (and the
    check unsolved) when Newton does not converge on ``fine``."""
    try:
        sol = solve(fine, transfer(disc, q, fine), delta, settings.tol, settings.max_iter)
    except NewtonError:
        return None, ResolutionCheck(fine.n_in, fine.n_out, fine.n_theta, False)

    def measures(d, x):
        return (force(d, x), amplitude(d, x, settings.circle)[0], contact_extremes(d, x)[1])
    (F, a, R), (F2, a2, R2) = measures(disc, q), measures(fine, sol.q)
    return sol, ResolutionCheck(fine.n_in, fine.n_out, fine.n_theta, True, abs(F2 / F - 1),
                                abs(a2 - a) / max(a, 1e-3), abs(R2 / R - 1))


def resolution_check(disc: Discretisation, q, delta: float, settings) -> ResolutionCheck:
    """Re-solve the converged state q of ``disc`` at ``delta`` on :func:`finer`
    (:func:`regrid`) and compare F~, a and R_max."""
    return regrid(disc, q, delta, finer(disc), settings)[1]
