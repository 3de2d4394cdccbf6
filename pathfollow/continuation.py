"""Continuation of solutions x(p) of G(x, p) = 0 in a parameter p.

Problem apart from path following (as BifurcationKit.jl keeps its
``BifurcationProblem`` apart from PALC and event detection): a problem
gives its corrector, the continuation here gives predictors, step control,
events and branch switching.

* :func:`natural_path`: p is the continuation variable; steps in log p
  (p > 0) of at most the factor ``max_ratio``, a secant predictor in log p
  (the tangent dx/dp for the first step when the problem gives it), a step
  whose corrector fails is shortened (its ratio square-rooted), events
  checked on every accepted step; :func:`natural`: its points at the targets.
* :func:`arclength`: pseudo-arclength in a projection of the solution,
  c(x, p) = C x + c p (e.g. (delta, amplitude)); predictor along the secant
  t of the last two points (the guess on the quadratic through the last three),
  corrector on G = 0 and t . (c(x, p) - c_pred) = 0,
  the step halved on failure and grown by 3/2 after an easy corrector;
  events checked on every accepted step.
* :func:`switch`: branch switching at a bifurcation (x_b, p_b) along its
  null vector v: points at prescribed amplitudes row . x = eps, p free.
* Events: :class:`Crossings` (report the solution at given values of p:
  a solve at fixed p from the interpolated path), :class:`Stop` (a
  condition that ends the path, e.g. a contact condition violated),
  :class:`SignChange` (a test function changing sign, located by bisection
  then Brent's method along the path).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .linalg import Bordered, Factors
from .nonlinear import NewtonError, Tolerances, newton
from .roots import bracketed_root

__all__ = ["Point", "natural", "natural_path", "Projection", "Path", "arclength", "switch", "Crossings",
           "Stop", "SignChange", "Found", "bordered", "tangent", "secant", "lagrange_weights"]


@dataclass(frozen=True)
class Point:
    """A solution ``x`` at the parameter ``p``; ``result``: how it was found
    (a :class:`pathfollow.NewtonResult`, or whatever the corrector returns)."""
    p: float
    x: np.ndarray
    result: object = field(default=None, repr=False)

    @property
    def iterations(self) -> int:
        return int(getattr(self.result, "iterations", 0))


def tangent(jacobian, dp, equilibrate: bool = True) -> np.ndarray:
    """dx/dp of a solution of G(x, p) = 0: G_x dx/dp = -G_p.

    ``jacobian``: G_x at the solution (a matrix, or its :class:`Factors`);
    ``dp``: G_p there.  The predictor of :func:`natural` and the exact
    sensitivity of a converged state."""
    factors = jacobian if isinstance(jacobian, Factors) else Factors.of(jacobian, equilibrate)
    return factors.solve(-np.asarray(dp, dtype=float))


def bordered(residual, jacobian, dp, tolerances: Tolerances = Tolerances(), *, scale=None,
             settle: float = 0.0, broyden: int = 0, jvp=None, what: str = "",
             remedy: str = ""):
    """The bordered corrector of a problem G(x, p) = 0 (for :func:`arclength`
    and :func:`switch`): Newton on z = (x, p) for

        G(x, p) = 0,   row_x . x + row_p p = target,

    with the Jacobian [[G_x, G_p], [row_x, row_p]].  ``residual(x, p)``,
    ``jacobian(x, p)`` (G_x) and ``dp(x, p)`` (G_p) are the problem's; the
    scale of p in the update is max(1, |p|).  Returns ``correct(guess_x,
    guess_p, row_x, row_p, target) -> Point`` whose ``result`` is the
    NewtonResult on z; ``settle``, ``broyden``: as in :func:`pathfollow.newton`.  A row
    that fixes p alone (row_x = 0) is the natural corrector: Newton on x at
    p = target / row_p exactly (the point's p is that value, bit for bit).

    ``jvp(x, p, v)``: G_x v, for :func:`pathfollow.newton`'s inexact Newton
    steps (GMRES preconditioned by LU factors); ``correct(...,
    factors=F)`` then starts from F, the factors of a G_x near the guess,
    bordered by the row (:class:`pathfollow.linalg.Bordered`) when p is free:
    no Jacobian is assembled while GMRES converges on them."""
    def correct(guess_x, guess_p, row_x, row_p, target, factors=None):
        n = len(guess_x)
        row_x = np.asarray(row_x, dtype=float)
        if factors is not None and jvp is None:
            raise ValueError("bordered: factors to start on need jvp (the Jacobian's "
                             "product) to be given")
        if row_p and not np.any(row_x):
            p = float(target / row_p)
            res = newton(lambda x: residual(x, p), lambda x: jacobian(x, p), guess_x,
                         tolerances, scale=scale, settle=settle, broyden=broyden,
                         factors=factors,
                         jvp=None if jvp is None else (lambda x, v: jvp(x, p, v)),
                         what=what, remedy=remedy)
            return Point(p, res.x, res)

        def F(z):
            return np.append(residual(z[:n], z[n]), row_x @ z[:n] + row_p * z[n] - target)

        def K(z):
            return np.block([[jacobian(z[:n], z[n]), np.asarray(dp(z[:n], z[n]))[:, None]],
                             [row_x[None, :], np.array([[row_p]])]])

        def size(z):
            inner = scale(z[:n]) if scale is not None else max(1.0, float(np.abs(z[:n]).max()))
            return np.append(np.broadcast_to(inner, (n,)), max(1.0, abs(z[n])))

        def Kv(z, v):
            return np.append(jvp(z[:n], z[n], v[:n]) + np.asarray(dp(z[:n], z[n])) * v[n],
                             row_x @ v[:n] + row_p * v[n])

        start = None
        if factors is not None:
            start = Bordered.of(factors, dp(guess_x, guess_p), row_x, row_p)
        res = newton(F, K, np.append(guess_x, guess_p), tolerances, scale=size,
                     settle=settle, broyden=broyden, factors=start,
                     jvp=None if jvp is None else Kv, what=what, remedy=remedy)
        return Point(float(res.x[n]), res.x[:n], res)
    return correct


def secant(p: float, near: Point, far: Point, log: bool = True) -> np.ndarray:
    """The secant predictor at p through two solutions (in log p by default):
    x = near.x + w (near.x - far.x), w = (p - p_near) / (p_near - p_far)."""
    if log:
        w = math.log(p / near.p) / math.log(near.p / far.p)
    else:
        w = (p - near.p) / (near.p - far.p)
    return near.x + w * (near.x - far.x)


def lagrange_weights(nodes, at: float) -> np.ndarray:
    """The weights w_i of the interpolating polynomial through ``nodes`` at
    ``at``: f(at) ~ sum_i w_i f(nodes_i) (extrapolation allowed)."""
    nodes = np.asarray(nodes, dtype=float)
    w = np.ones(len(nodes))
    for i, si in enumerate(nodes):
        for j, sj in enumerate(nodes):
            if j != i:
                w[i] *= (at - sj) / (si - sj)
    return w


def _events(events, a: Point, b: Point, found: list):
    """Check the events in order on the step (a, b), appending what they find
    to ``found``; the first Found that stops the path, or None."""
    for event in events:
        hit = event(a, b)
        if hit is None:
            continue
        found.append(hit)
        if hit.stop:
            return hit
    return None


def _accept(points: list, new: Point, on_point) -> None:
    points.append(new)
    if on_point is not None:
        on_point(new)


def natural_path(solve, start: Point, targets, *, max_ratio: float, tangent=None,
                 shortest: float = 1e-4, events=(), on_point=None) -> "Path":
    """Natural continuation through the parameters ``targets`` (> 0), with events.

    Parameters
    ----------
    solve : callable(guess, p) -> Point
        The corrector at fixed p; raises NewtonError when it fails.
    start : Point
        A solution at start.p.
    targets : sequence of float
        Strictly increasing from start.p upwards, or strictly decreasing from
        it downwards (the first target sets the direction).
    max_ratio : float
        The largest factor between consecutive parameters (> 1): the path
        steps in log p, each step p_(k+1) = p_k * max_ratio (or to the next
        target), intermediate points inserted as needed.
    tangent : callable(Point) -> ndarray, optional
        dx/dp at a solution: the predictor of the first step (else the
        start itself); later steps take the secant in log p.
    shortest : float
        A step whose corrector fails has its ratio square-rooted; a step of
        ratio below 1 + shortest that still fails ends the path.
    events : sequence of callable(a, b) -> Found | None
        Checked in order on every accepted step (as in :func:`arclength`); a
        Found with ``stop`` True ends the path before b is accepted.
    on_point : callable(Point), optional
        Called with every accepted point after its events.

    Returns
    -------
    Path
        ``points``: the start and every accepted point (targets and the
        points inserted between them); ``complete`` when every target was
        reached; else ``message`` says why not and ``error`` holds the
        corrector's last NewtonError (None when an event stopped the path).
    """
    if not max_ratio > 1:
        raise ValueError(f"max_ratio = {max_ratio!r}: must be > 1")
    targets = [float(t) for t in np.atleast_1d(targets)]
    if any(not (math.isfinite(t) and t > 0) for t in targets):
        raise ValueError(f"targets {targets}: the parameters must be finite and > 0")
    up = not targets or targets[0] >= start.p
    if any((b <= a) if up else (b >= a) for a, b in zip(targets, targets[1:])):
        raise ValueError(f"targets must {'increase' if up else 'decrease'} strictly away from "
                         f"the start {start.p:g}")
    ratio = max_ratio if up else 1.0 / max_ratio
    points, found = [start], []
    prev, cur = None, start
    for target in targets:
        while (cur.p < target) if up else (cur.p > target):
            p = min(target, cur.p * ratio) if up else max(target, cur.p * ratio)
            while True:
                if prev is not None:
                    guess = secant(p, cur, prev)
                elif tangent is not None:
                    guess = cur.x + (p - cur.p) * tangent(cur)
                else:
                    guess = cur.x
                try:
                    new = solve(guess, p)
                    break
                except NewtonError as exc:
                    if abs(math.log(p / cur.p)) < math.log1p(shortest):
                        return Path(tuple(points), tuple(found), False,
                                    f"no converged state at p = {p:.6g} (the step from "
                                    f"{cur.p:.6g} shortened to the ratio 1 + {shortest:g}): "
                                    f"{exc}", len(points) - 1, exc)
                    p = cur.p * math.sqrt(p / cur.p)
            stop = _events(events, cur, new, found)
            if stop is not None:
                return Path(tuple(points), tuple(found), False, stop.message, len(points) - 1)
            _accept(points, new, on_point)
            prev, cur = cur, new
    return Path(tuple(points), tuple(found), True, "", len(points) - 1)


def natural(solve, start: Point, targets, *, max_ratio: float, tangent=None,
            shortest: float = 1e-4) -> list:
    """The points at each of ``targets`` by :func:`natural_path` (no events).

    Returns a list of Point, one per target (the start itself for a target
    equal to start.p); re-raises the corrector's NewtonError when a step
    cannot be shortened further.
    """
    path = natural_path(solve, start, targets, max_ratio=max_ratio, tangent=tangent,
                        shortest=shortest)
    if path.error is not None:
        raise path.error
    by_p = {}
    for point in path.points:
        by_p.setdefault(point.p, point)
    return [by_p[float(t)] for t in np.atleast_1d(targets)]


@dataclass(frozen=True)
class Projection:
    """The coordinates in which arclength is measured,

        c(x, p) = (C x + c p,  w * x),

    the rows C, c of chosen observables (e.g. the parameter and an
    amplitude) and, when ``weight`` w is given, the state itself scaled
    unknown by unknown (BifurcationKit's theta-weighted norm, with C and c
    the parameter's part).  Without w a fold whose null vector C does not
    see is a point where the arclength constraint is tangent to the path
    (the bordered Jacobian singular there); with w the path turns through
    it."""
    C: np.ndarray
    c: np.ndarray
    weight: np.ndarray | None = None

    def __call__(self, x, p) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        head = self.C @ x + self.c * p
        return head if self.weight is None else np.concatenate([head, self.weight * x])

    def rows(self, t) -> tuple:
        """The corrector's constraint rows (row_x, row_p) of t . c(x, p)
        for a direction t in these coordinates."""
        t = np.asarray(t, dtype=float)
        k = len(self.c)
        row_x = t[:k] @ self.C
        if self.weight is not None:
            row_x = row_x + self.weight * t[k:]
        return row_x, float(t[:k] @ self.c)


@dataclass(frozen=True)
class Found:
    """An event found on a step: its name, the parameter, the point there
    (None when there is none), a description, whether the path ends there, and
    the step (a, b) on which it was found."""
    name: str
    p: float
    point: Point | None
    message: str = ""
    stop: bool = False
    bracket: tuple = ()


class Crossings:
    """Report the solution at each value of ``values`` that the path crosses:
    ``solve(guess, p)`` at that p, handed to ``emit(point)``.  The guess is
    the quadratic in p through the step's two points and the point before
    them (the previous step's start, when p is monotone over the three and
    the states are of one size), else the linear interpolation of the
    step's two points.  A failed solve stops the path."""

    name = "crossing"

    def __init__(self, values, solve, emit, label: str = "p"):
        self.pending = sorted(float(v) for v in values)
        self.solve, self.emit, self.label = solve, emit, label
        self._last = None               # the previous step (a, b)

    @staticmethod
    def _guess(before, a: Point, b: Point, v: float) -> np.ndarray:
        if before is not None and before.x.shape == a.x.shape \
                and (before.p - a.p) * (a.p - b.p) > 0:
            w = lagrange_weights((before.p, a.p, b.p), v)
            return w[0] * before.x + w[1] * a.x + w[2] * b.x
        w = (v - a.p) / (b.p - a.p)
        return a.x + w * (b.x - a.x)

    def aim(self, p_from: float, p_to: float):
        """The first pending value a step from p_from towards p_to reaches
        (p_from excluded, p_to included), or None: :func:`arclength` lands
        its step there, and the crossing is that point (no second solve)."""
        ahead = [v for v in self.pending if (p_from < v <= p_to) or (p_to <= v < p_from)]
        return (min(ahead) if p_to > p_from else max(ahead)) if ahead else None

    def __call__(self, a: Point, b: Point):
        before = self._last[0] if self._last is not None and self._last[1] is a else None
        self._last = (a, b)
        crossed = [v for v in self.pending if (a.p < v <= b.p) or (b.p <= v < a.p)]
        for v in sorted(crossed, reverse=b.p < a.p):
            if v == b.p:                    # the step landed on it
                self.emit(b)
                self.pending.remove(v)
                continue
            guess = self._guess(before, a, b, v)
            try:
                point = self.solve(guess, v)
            except NewtonError as exc:
                return Found("stop", v, None,
                             f"no converged state at {self.label} = {v:g}: {exc}", True)
            self.emit(point)
            self.pending.remove(v)
        return None

    @property
    def done(self) -> bool:
        return not self.pending


class Stop:
    """End the path at the first point where ``check(point)`` returns a reason."""

    name = "stop"

    def __init__(self, check):
        self.check = check

    def __call__(self, a: Point, b: Point):
        why = self.check(b)
        return Found("stop", b.p, None, why, True) if why else None


class SignChange:
    """A test function ``test(point)`` changing sign between two points of the
    path, located by Brent's method on the segment: the points in between are
    corrected at fixed fractions ``w`` of the step by ``between(a, b, w)``
    (e.g. the pseudo-arclength corrector on the interpolated hyperplane);
    ``between=None``: not located, the Found reports the step (``bracket``,
    ``point`` None, p the step's far end), e.g. for a root solve of the
    caller's own.  ``stop``: the path ends there (else it goes on and the
    event is recorded)."""

    def __init__(self, name, test, between, *, stop: bool = False, xtol: float = 1e-10):
        self.name, self.test, self.between = name, test, between
        self.stop, self.xtol = stop, xtol

    def __call__(self, a: Point, b: Point):
        ta, tb = self.test(a), self.test(b)
        if ta == 0 or tb == 0 or (ta > 0) == (tb > 0):
            return None
        if self.between is None:
            return Found(self.name, b.p, None, f"{self.name} between p = {a.p:.10g} and "
                         f"{b.p:.10g}", self.stop, (a, b))
        root = bracketed_root(lambda w: self._at(a, b, w), 0.0, 1.0, xtol=self.xtol,
                              value=lambda pt_t: pt_t[1])
        point = root.at_root[0]
        return Found(self.name, point.p, point, f"{self.name} at p = {point.p:.10g}", self.stop,
                     (a, b))

    def _at(self, a, b, w):
        point = a if w == 0 else b if w == 1 else self.between(a, b, w)
        return point, self.test(point)


@dataclass(frozen=True)
class Path:
    """The result of :func:`arclength` and :func:`natural_path`: the points,
    the events found (in order), whether it ended because it reached what it
    was for (``complete``) and otherwise why it stopped (``message``), the
    accepted steps, and the corrector's NewtonError that ended it (if one did)."""
    points: tuple
    found: tuple
    complete: bool
    message: str
    steps: int
    error: Exception | None = None


def _predict(points, projection, ds: float) -> tuple:
    """The predictor (x, p) a chord ds (in the projection) past the last
    point: the quadratic through the last three points, parametrised by
    their chord lengths (O(ds^3)), or, with two points (or states of
    different sizes), the secant (O(ds^2))."""
    a, b = points[-2], points[-1]
    ca, cb = projection(a.x, a.p), projection(b.x, b.p)
    l2 = float(np.linalg.norm(cb - ca))
    if len(points) >= 3 and points[-3].x.shape == b.x.shape:
        z = points[-3]
        l1 = float(np.linalg.norm(ca - projection(z.x, z.p)))
        if l1 > 0:
            w = lagrange_weights((-l1, 0.0, l2), l2 + ds)
            return w[0] * z.x + w[1] * a.x + w[2] * b.x, float(w @ (z.p, a.p, b.p))
    f = ds / l2
    return b.x + f * (b.x - a.x), b.p + f * (b.p - a.p)


def arclength(correct, a: Point, b: Point, projection: Projection, *, step: float,
              min_step: float, max_steps: int, easy: int = 4, events=(),
              done=lambda: False, on_point=None, label: str = "p",
              max_turn: float = 1.0, aim=None) -> Path:
    """Pseudo-arclength continuation from the last two points a, b.

    Parameters
    ----------
    correct : callable(guess_x, guess_p, row_x, row_p, target) -> Point
        The bordered corrector: G(x, p) = 0 and row_x . x + row_p p = target;
        raises NewtonError when it fails.
    a, b : Point
        The path so far (its secant is the first predictor).
    projection : Projection
        The coordinates in which the arclength is measured.
    step, min_step : float
        The largest step and the step below which the path is given up.
    max_steps : int
        Accepted steps before the path is given up.
    easy : int
        A corrector that needed at most this many iterations grows the step by 3/2.
    events : sequence of callable(a, b) -> Found | None
        Checked in order on every accepted step; a Found with ``stop`` True
        ends the path.  An event that raises NewtonError (its own solve
        inside the step, e.g. a :class:`SignChange` locating a root, did not
        converge) refuses the step, which is halved as after a failed
        corrector; what the events found on it is dropped (so an event that
        may raise goes before those that act on the step, as Crossings does).
    done : callable() -> bool
        True when the path has reached what it is for (e.g. every crossing).
    on_point : callable(Point), optional
        Called with every accepted point after its events.
    label : str
        The parameter's name in messages.
    max_turn : float
        Continuity: a corrected point farther than ``max_turn * ds`` from the
        predicted one, in the projection or in the state (scaled by the
        predictor's own step), is a jump to another branch: the step is
        refused and halved.  A path that cannot go on without jumping stops
        with a 'snap' event (the last point and the state the corrector
        jumped to).
    aim : callable(p_from, p_to) -> float | None, optional
        A value of p the predicted step would reach (e.g.
        :meth:`Crossings.aim`): the step is shortened to land on it, its
        corrector at that p (the natural step); None: the arclength step.

    Returns
    -------
    Path
    """
    points, found = [a, b], []
    ca, cb = projection(a.x, a.p), projection(b.x, b.p)
    ds = min(step, 2 * float(np.linalg.norm(cb - ca)))
    n = 0
    while not done():
        if n >= max_steps:
            return Path(tuple(points), tuple(found), False,
                        f"max_steps = {max_steps} arclength steps were not enough", n)
        a, b = points[-2], points[-1]
        ca, cb = projection(a.x, a.p), projection(b.x, b.p)
        chord = cb - ca
        length = float(np.linalg.norm(chord))
        t = chord / length
        target_c = cb + ds * t
        guess, guess_p = _predict(points, projection, ds)
        row_x, row_p = projection.rows(t)
        target = float(t @ target_c)
        length_of_step = ds
        land = aim(b.p, guess_p) if aim is not None else None
        if land is not None:                # shorten the step to land on it
            length_of_step = ds * (land - b.p) / (guess_p - b.p)
            guess, _ = _predict(points, projection, length_of_step)
            guess_p = land
            row_x, row_p, target = np.zeros_like(row_x), 1.0, land
            target_c = projection(guess, land)
        try:
            new = correct(guess, guess_p, row_x, row_p, target)
        except NewtonError as exc:
            ds /= 2
            if ds < min_step:
                return Path(tuple(points), tuple(found), False,
                            f"the arclength step fell below min_step = {min_step:g} near "
                            f"{label} = {b.p:.4g} (last corrector: {exc})", n, exc)
            continue
        off = float(np.linalg.norm(projection(new.x, new.p) - target_c)) / length_of_step
        scale = max(1.0, float(np.abs(guess).max()))
        moved = float(np.abs(guess - b.x).max()) / scale
        off_state = float(np.abs(new.x - guess).max()) / scale / max(moved, 1e-300)
        if off > max_turn or off_state > max(max_turn, 1.0) * 4:
            ds /= 2
            if ds < min_step:
                snap = Found("snap", b.p, new,
                             f"snap near {label} = {b.p:.6g}: no continuous path on (the "
                             f"corrector jumps to a state at {label} = {new.p:.6g}, "
                             f"{off:.2g} step lengths off the predicted point); a fold or "
                             "a loss of stability", True)
                found.append(snap)
                return Path(tuple(points), tuple(found), False, snap.message, n)
            continue
        mark = len(found)
        try:
            stop = _events(events, b, new, found)
        except NewtonError as exc:
            # an event's solve inside the step (a root located between b and
            # new) did not converge: the step is too long to locate it on,
            # refused and halved as a failed corrector is
            del found[mark:]
            ds /= 2
            if ds < min_step:
                return Path(tuple(points), tuple(found), False,
                            f"the arclength step fell below min_step = {min_step:g} near "
                            f"{label} = {b.p:.4g} (locating an event inside the step: {exc})",
                            n, exc)
            continue
        if stop is not None:                # the step is refused: not counted
            return Path(tuple(points), tuple(found), False, stop.message, n)
        n += 1
        _accept(points, new, on_point)
        if new.iterations <= easy:
            ds = min(1.5 * ds, step)
    return Path(tuple(points), tuple(found), True, "", n)


def switch(correct, x_b, p_b: float, v, row, amplitudes) -> list:
    """Branch switching at the bifurcation (x_b, p_b) along the null vector ``v``.

    Points with ``row . x = eps`` for each eps of ``amplitudes`` (p free), the
    first from the guess x_b + eps v, each next one from the previous point
    scaled by the ratio of the amplitudes.  ``correct`` as in :func:`arclength`.
    """
    out = []
    guess, last = np.asarray(x_b) + amplitudes[0] * np.asarray(v), None
    for eps in amplitudes:
        if last is not None:
            guess = x_b + (eps / last[0]) * (last[1].x - x_b)
        point = correct(guess, p_b, np.asarray(row), 0.0, float(eps))
        out.append(point)
        last = (eps, point)
    return out
