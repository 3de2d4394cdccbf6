"""Continuation of the base state in delta = d / h from the small-d plate."""
from __future__ import annotations

import math

import numpy as np

from . import chebyshev as cheb
from .blas import single_threaded
from .lifted import NewtonError, newton, plate_guess
from .sheet import Problem
from .state import BaseState

__all__ = ["solve", "continuation", "from_guess", "solve_fixed_radius", "DELTA_START"]

#: First lift of a continuation: nearly linear plate, so the plate guess converges.
DELTA_START = 0.05


def _state(problem, delta, n, u, its, res, X_fixed=None) -> BaseState:
    W, Psi = u[:n], u[n:2 * n]
    tail = max(cheb.tail(W), cheb.tail(Psi))
    X = u[2 * n + 1] if X_fixed is None else X_fixed
    return BaseState(problem=problem, delta=float(delta), N=n, X=float(X),
                     F=float(u[2 * n]), W=W, Psi=Psi, residual=res, iterations=its, tail=tail)


def _resample(state: BaseState, n: int) -> np.ndarray:
    if state.N == n:
        return state.vector
    E = cheb.interp(state.N, cheb.nodes(n))
    return np.concatenate([E @ state.W, E @ state.Psi, [state.F, state.X]])


def from_guess(problem: Problem, delta: float, guess, n: int = 96) -> BaseState:
    """One Newton solve at ``delta`` from a neighbouring state or an unknown vector."""
    _check_delta(delta)
    u0 = _resample(guess, n) if isinstance(guess, BaseState) else np.asarray(guess, float)
    u, its, res = newton(u0, problem, delta, n)
    return _state(problem, delta, n, u, its, res)


def _check_delta(delta):
    if not (math.isfinite(delta) and delta > 0):
        raise ValueError(f"delta = d/h = {delta}: the lift must be positive and finite")


@single_threaded
def continuation(problem: Problem, deltas, n: int = 96, start: BaseState | None = None,
                 max_ratio: float = 1.3, X_fixed: float | None = None):
    """States at each delta of the increasing sequence ``deltas``.

    Starts from the plate solution at min(DELTA_START, deltas[0]) (or from
    ``start``), steps in log delta with a secant predictor, never by more than
    the factor ``max_ratio``, and halves a step whose Newton fails.
    Returns a list of :class:`BaseState`, one per requested delta.  With
    ``X_fixed`` the radius is prescribed (see :func:`solve_fixed_radius`).
    """
    deltas = [float(d) for d in np.atleast_1d(deltas)]
    for d in deltas:
        _check_delta(d)
    if any(b <= a for a, b in zip(deltas, deltas[1:])):
        raise ValueError("deltas must increase strictly")
    if start is None:
        d0 = min(DELTA_START, deltas[0])
        u0 = plate_guess(problem, d0, n, X_fixed)
        u, its, res = newton(u0, problem, d0, n, X_fixed=X_fixed)
        prev = [(math.log(d0), u)]
        current = d0
        states = [_state(problem, d0, n, u, its, res, X_fixed)] if d0 == deltas[0] else []
        todo = deltas[1:] if d0 == deltas[0] else deltas
    else:
        prev = [(math.log(start.delta), _resample(start, n))]
        current = start.delta
        states, todo = [], deltas
    for target in todo:
        if target < current:
            raise ValueError(f"delta = {target} lies below the start {current}")
        while current < target:
            step_to = min(target, current * max_ratio)
            while True:
                lt = math.log(step_to)
                if len(prev) == 2:
                    (l0, u0), (l1, u1) = prev
                    guess = u1 + (u1 - u0) * (lt - l1) / (l1 - l0)
                else:
                    guess = prev[-1][1]
                try:
                    u, its, res = newton(guess, problem, step_to, n, X_fixed=X_fixed)
                    break
                except NewtonError:
                    if step_to / current < 1.0 + 1e-4:
                        raise
                    step_to = current * math.sqrt(step_to / current)
            prev = (prev + [(lt, u)])[-2:]
            current = step_to
        states.append(_state(problem, current, n, u, its, res, X_fixed))
    return states


def solve(problem: Problem, delta: float, n: int = 96, guess: BaseState | None = None) -> BaseState:
    """The base state at ``delta``: by Newton from ``guess`` when given, else by
    continuation from the small-lift plate solution."""
    if guess is not None:
        return from_guess(problem, delta, guess, n)
    return continuation(problem, [delta], n)[-1]


def solve_fixed_radius(problem: Problem, delta: float, X: float, n: int = 96) -> BaseState:
    """A disk of prescribed radius X (no free boundary): W(X) = W'(X) = 0.

    With ``problem.gravity = 0`` and ``outer = 'clamped'`` this is the clamped
    plate under a central lift whose membrane limit is Schwerin's solution,
    F a^2 / (E h d^3) -> pi / 3 at nu = 1/3 (S4-S6); in these units
    F a^2 / (E h d^3) = F X^2 / (12 (1 - nu^2) delta^3).
    """
    if not X > problem.x0:
        raise ValueError(f"X = {X} must exceed x0 = {problem.x0}")
    return continuation(problem, [delta], n, X_fixed=float(X))[-1]
