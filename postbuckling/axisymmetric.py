"""The axisymmetric branch of the 2-D discretisation (theta-dependence off).

Starts from the small-lift plate (Eqs. 15-17: W = delta (1 - xi^4 +
4 xi^2 ln xi), X = 2^(3/2) delta^(1/4), Phi = 0), independently of
:mod:`basestates`, and continues in delta by ``pathfollow.natural`` (the
tangent for the first step, then the secant in log delta).  The
state of one angular point (``n_theta = 1``) is exact for any number of
angular points (:func:`spread`).
"""
from __future__ import annotations

import numpy as np

from basestates import plate
from harness.blas import single_threaded
from pathfollow import Point, natural_path

from .fvk import Discretisation, Fields
from .newton import Solution, solve, tangent

__all__ = ["plate_guess", "axisymmetric_path", "axisymmetric_branch", "spread", "DELTA_PLATE"]

#: the lift of the plate start
DELTA_PLATE = 0.05
#: the continuation's largest ratio of consecutive lifts
GROWTH = 1.35


def plate_guess(disc: Discretisation, delta: float) -> np.ndarray:
    """The linear plate's solution as a starting guess (Eqs. 15-17,
    :mod:`basestates.plate`, the same as the 1-D solver's)."""
    x0 = disc.problem.x0
    X = plate.radius(x0, delta)
    R = np.full(disc.n_theta, X)
    inner, _ = disc.patches(R)
    W = plate.deflection(delta, inner.x, x0, X)
    return disc.pack(Fields(W, 0 * W, np.zeros((disc.n_out, disc.n_theta)), R))


def spread(disc: Discretisation, q_axi) -> np.ndarray:
    """An axisymmetric state of ``n_theta = 1`` on the angular grid of ``disc``."""
    f = disc.with_theta(1).unpack(q_axi)
    t = disc.n_theta
    return disc.pack(Fields(np.repeat(f.W, t, 1), np.repeat(f.phi_in, t, 1),
                            np.repeat(f.phi_out, t, 1), np.repeat(f.R, t)))


@single_threaded
def axisymmetric_path(disc: Discretisation, deltas, start: Solution | None = None, *,
                      events=(), on_point=None):
    """The axisymmetric path through increasing ``deltas`` (``pathfollow.natural_path``).

    ``disc`` must have n_theta = 1; consecutive lifts differ by at most the
    factor GROWTH (intermediate lifts inserted), the first step predicted by
    the exact tangent.  ``start``: a Solution below deltas[0] (default: the
    plate at min(DELTA_PLATE, deltas[0])).  ``events``, ``on_point``: as in
    ``natural_path`` (their points' ``result`` is the Solution).  A
    :class:`LiftOff` of the corrector propagates (the states accepted before
    it reached ``on_point``).  Returns the ``pathfollow.Path``.
    """
    if disc.n_theta != 1:
        raise ValueError("the axisymmetric path needs n_theta = 1 (use spread())")
    deltas = [float(d) for d in np.atleast_1d(deltas)]
    if start is None:
        d0 = min(DELTA_PLATE, deltas[0])
        start = solve(disc, plate_guess(disc, d0), d0)

    def at(guess, delta):
        sol = solve(disc, guess, delta)
        return Point(sol.delta, sol.q, sol)

    return natural_path(at, Point(start.delta, start.q, start), deltas, max_ratio=GROWTH,
                        tangent=lambda p: tangent(disc, p.result), events=events,
                        on_point=on_point)


def axisymmetric_branch(disc: Discretisation, deltas, start: Solution | None = None):
    """Axisymmetric states at increasing ``deltas`` (n_theta of ``disc`` must be 1).

    Intermediate lifts are inserted so that consecutive lifts differ by at
    most the factor GROWTH; a lift below the start is refused (ValueError).
    Returns the Solutions at ``deltas``, one per lift; re-raises the
    corrector's NewtonError (or LiftOff) where the path ends early.
    """
    deltas = [float(d) for d in np.atleast_1d(deltas)]
    path = axisymmetric_path(disc, deltas, start)
    if path.error is not None:
        raise path.error
    by_delta = {}
    for p in path.points:
        by_delta.setdefault(p.p, p.result)
    return [by_delta[d] for d in deltas]
