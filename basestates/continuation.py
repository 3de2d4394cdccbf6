"""Continuation of the base state in delta = d / h from the small-d plate.

:func:`branch` follows the loading branch through a sequence of lifts,
:func:`solve` gives one state (by one Newton solve from ``start`` when
given, else by continuation), :func:`solve_fixed_radius` the disk of given
radius (Schwerin's check).  docs/derivation.md section 2.
"""
from __future__ import annotations

import math

import numpy as np


from . import chebyshev as cheb
from . import slipfront
from harness.blas import single_threaded
from pathfollow import Point, SignChange, bracketed_root, natural, natural_path

from .contact import LiftOff
from .lifted import N_BASE_DEFAULT, NewtonError, check_points, newton, plate_guess
from .sheet import Problem
from .state import BaseState

__all__ = ["solve", "branch", "solve_fixed_radius", "slip_onset", "check_lift", "DELTA_START",
           "MAX_RATIO", "PLATE_RATIO"]

#: First lift of a continuation: nearly linear plate, so the plate guess converges.
DELTA_START = 0.05
#: largest continuation step (factor in d/h) of :func:`branch`
MAX_RATIO = 1.3
#: largest continuation step (factor in d/h) in the nearly linear plate regime d/h <~ 2
PLATE_RATIO = 3.0


def _state(problem, N, point: Point, X_fixed=None) -> BaseState:
    """The BaseState of a converged continuation point (its residual relative
    to the unknowns' size, max(1, max |u|))."""
    u, res = point.x, point.result
    W, Psi = u[:N], u[N:2 * N]
    tail = max(cheb.tail(W), cheb.tail(Psi))
    X = u[2 * N + 1] if X_fixed is None else X_fixed
    return BaseState(problem=problem, delta=float(point.p), N=N, X=float(X),
                     F=float(u[2 * N]), W=W, Psi=Psi,
                     residual=float(res.residual / max(1.0, np.abs(u).max())),
                     iterations=res.iterations, tail=tail)


def _corrector(problem, N, X_fixed=None):
    """The Newton solve at fixed delta, as a continuation corrector."""
    def solve(guess, delta):
        return Point(float(delta), *_xr(newton(guess, problem, delta, N, X_fixed=X_fixed)))
    return solve


def _xr(result):
    return result.x, result


def _unknowns(start, N: int) -> np.ndarray:
    """Newton unknowns on N points from a BaseState (resampled) or a vector."""
    if not isinstance(start, BaseState):
        return np.asarray(start, dtype=float)
    if start.N == N:
        return start.vector
    E = cheb.interp(start.N, cheb.nodes(N))
    return np.concatenate([E @ start.W, E @ start.Psi, [start.F, start.X]])


def _needs_gravity(problem) -> None:
    if problem.gravity == 0:
        raise ValueError("gravity = 0: a weightless sheet has no free detachment radius (R "
                         "grows without bound); give the radius with "
                         "basestates.solve_fixed_radius(problem, delta, X)")


def check_lift(delta) -> None:
    """Refuse a lift that is not positive and finite (ValueError naming delta)."""
    if isinstance(delta, (bool, str)) or not isinstance(delta, (int, float, np.integer,
                                                               np.floating)):
        raise ValueError(f"delta = {delta!r}: the lift d/h must be a number (e.g. 8.0)")
    if not (math.isfinite(delta) and delta > 0):
        raise ValueError(f"delta = d/h = {delta}: the lift must be positive and finite")


@single_threaded
def branch(problem: Problem, deltas, N: int = N_BASE_DEFAULT, start: BaseState | None = None,
           max_ratio: float = MAX_RATIO, X_fixed: float | None = None) -> list:
    """States at each delta of the increasing sequence ``deltas``.

    Starts from the plate solution at min(DELTA_START, deltas[0]) (or from
    the state ``start``) by ``pathfollow.natural``: steps in log delta with
    a secant predictor, never by more than the factor ``max_ratio``, a step
    whose Newton fails shortened.  Returns a list of :class:`BaseState`, one per requested delta.
    With ``X_fixed`` the radius is prescribed (see :func:`solve_fixed_radius`).
    """
    check_points(N)
    if X_fixed is None:
        _needs_gravity(problem)
    for d in np.atleast_1d(deltas):
        check_lift(d.item() if isinstance(d, np.generic) else d)
    deltas = [float(d) for d in np.atleast_1d(deltas)]
    if any(b <= a for a, b in zip(deltas, deltas[1:])):
        raise ValueError("deltas must increase strictly")
    solve_at = _corrector(problem, N, X_fixed)
    if start is None:
        d0 = min(DELTA_START, deltas[0])
        first = solve_at(plate_guess(problem, d0, N, X_fixed), d0)
    else:
        first = Point(start.delta, _unknowns(start, N))
    out = []
    for p in natural(solve_at, first, deltas, max_ratio=max_ratio):
        if p.result is None:                 # the start itself, asked for again
            out.append(start if start.N == N else solve(problem, p.p, N, start=start))
        else:
            out.append(_state(problem, N, p, X_fixed))
    return out


def solve(problem: Problem, delta: float, N: int = N_BASE_DEFAULT, start=None) -> BaseState:
    """The base state at ``delta``.

    With ``start`` (a neighbouring :class:`BaseState`, resampled to N if
    needed, or a vector of Newton unknowns) one damped Newton solve from it;
    raises :class:`NewtonError` if it does not converge.  Without, continuation
    from the small-lift plate solution (:func:`branch`).
    """
    check_lift(delta)
    check_points(N)
    _needs_gravity(problem)
    if start is None:
        return branch(problem, [delta], N)[-1]
    return _state(problem, N, _corrector(problem, N)(_unknowns(start, N), delta))


def solve_fixed_radius(problem: Problem, delta: float, X: float,
                       N: int = N_BASE_DEFAULT) -> BaseState:
    """A disk of prescribed radius X (no free boundary): W(X) = W'(X) = 0.

    With ``problem.gravity = 0`` and ``outer = 'clamped'`` this is the clamped
    plate under a central lift whose membrane limit is Schwerin's solution,
    F a^2 / (E h d^3) -> pi / 3 at nu = 1/3 (S4-S6); in these units
    F a^2 / (E h d^3) = F X^2 / (12 (1 - nu^2) delta^3).
    """
    if not X > problem.x0:
        raise ValueError(f"X = {X} must exceed x0 = {problem.x0}")
    return branch(problem, [delta], N, X_fixed=float(X))[-1]


def _front_gap(state: BaseState) -> float:
    """x* - A of the partial-slip front implied by the state's sigma_rr(X),
    continued past A (positive once the whole sheet slides)."""
    p = state.problem
    return float(slipfront.front_ratio(p, state.X, state.sigma_rr_X) * state.X - p.A)


def _march_to_slip(p: Problem, N: int, prev: BaseState, delta_max: float, ratio: float):
    """The step (a, b) of the partial-slip branch where x* - A changes sign:
    ``pathfollow.natural_path`` up from ``prev`` in steps of at most ``ratio``
    (one Newton each; a failed or unresolved state shortens the step, down to
    the ratio 1.05), the sign a ``SignChange`` event."""
    corrector = _corrector(p, N)

    def solve_at(guess, d):
        try:
            st = _state(p, N, corrector(guess, d))
        except LiftOff as exc:
            raise ValueError(f"no d*: the sheet lifts off (R reaches a) at d/h <= {d:g} "
                             f"before the whole contact region slides ({exc})") from None
        if not st.converged:
            raise NewtonError(f"the base state at d/h = {d:g} is not resolved with N = {N} "
                              "(raise N)")
        return Point(d, st.vector, st)

    change = SignChange("the whole sheet slides", lambda pt: _front_gap(pt.result), None,
                        stop=True)
    path = natural_path(solve_at, Point(prev.delta, _unknowns(prev, N), prev), [delta_max],
                        max_ratio=ratio, shortest=0.05, events=[change])
    if path.found:
        a, b = path.found[-1].bracket
        return a.result, b.result
    if path.error is not None:
        raise ValueError(f"no d*: {path.message}")
    raise ValueError(f"the slip front r* stays inside the sheet up to d/h = {delta_max:g} "
                     "(raise delta_max)")


@single_threaded
def slip_onset(problem: Problem, N: int = N_BASE_DEFAULT, delta_max: float = 1e3,
               ratio: float = 2.0, states=()) -> float:
    """d* / h: the lift at which the slip front r* of the loading branch reaches a.

    Computed on the partial-slip branch of ``problem`` whatever its ``slip``
    (d* is a property of the sheet): r* grows with d (S36), and d* is the root
    of r*(d) = a, bracketed on continued states and refined by Brent's method.
    ``states``: resolved base states of the partial-slip problem at N already
    at hand (e.g. those of a threshold search); the bracket is taken from them
    where they straddle d*, else the march (``pathfollow.natural_path``, the
    sign of x* - A an event) continues from the largest one below it (steps
    of ``ratio``, shortened where they overshoot into unresolved states),
    else from the small-lift plate.
    Returns 0.0 when the sheet slides everywhere from the start (tau = 0, or
    A = inf at fixed tau).  Raises ValueError (with the reason) when the
    sheet lifts off first, the front stays inside up to ``delta_max``, a base
    state does not converge or is not resolved at N.
    """
    check_points(N)
    p = problem.with_(slip="partial")
    if p.friction == 0.0 or p.outer == "clamped":
        return 0.0

    def state(delta, start=None):
        try:
            s = (branch(p, [delta], N, start=start, max_ratio=ratio)[-1] if start is None
                 or delta / start.delta > ratio else solve(p, delta, N, start=start))
        except LiftOff as exc:
            raise ValueError(f"no d*: the sheet lifts off (R reaches a) at d/h <= "
                             f"{delta:g} before the whole contact region slides ({exc})"
                             ) from None
        except NewtonError as exc:
            raise ValueError(f"no d*: the base state did not converge at d/h = {delta:g} "
                             f"({exc})") from None
        if not s.converged:
            raise ValueError(f"no d*: the base state at d/h = {delta:g} is not resolved with "
                             f"N = {N} (raise N)")
        return s

    known = sorted((s for s in states if s.N == N and s.converged and s.problem == p),
                   key=lambda s: s.delta)              # states of the partial branch only
    below = [s for s in known if _front_gap(s) < 0]
    above = [s for s in known if _front_gap(s) >= 0]
    prev = below[-1] if below else state(DELTA_START)
    if _front_gap(prev) >= 0:
        raise ValueError(f"the whole sheet slides already at d/h = {DELTA_START:g}: d* is "
                         "below it (a very small sheet or little friction)")
    nxt = min((s for s in above if s.delta > prev.delta), key=lambda s: s.delta, default=None)
    if nxt is None:
        prev, nxt = _march_to_slip(p, N, prev, delta_max, ratio)
    pool = {prev.delta: prev, nxt.delta: nxt}

    def gap(delta):
        near = min(pool.values(), key=lambda s: abs(s.delta - delta))
        s = state(delta, near)
        pool[delta] = s
        return _front_gap(s)

    return bracketed_root(gap, prev.delta, nxt.delta, xtol=1e-10 * nxt.delta, rtol=1e-12).x
