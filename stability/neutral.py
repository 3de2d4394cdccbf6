"""The threshold by Newton on the neutral curve lambda_min(delta, m) = 0.

m is a real parameter of the operator (docs/derivation.md section 4), so the
neutral curve d_w(m) is smooth; its minimiser m_c solves

    lambda(delta, m) = 0,   d lambda / d m (delta, m) = 0

(on the curve, d_w'(m) = -lambda_m / lambda_delta, which vanishes with
lambda_m).  Both equations are converged together by Newton's method: the
first row of the Jacobian, (lambda_delta, lambda_m), is exact
(:mod:`stability.sensitivity`: left and right eigenvectors of the reduced
pencil, the base-state tangent dU/d delta and complex-step derivatives of the
pencil); the second, (lambda_m,delta, lambda_mm), is the central difference
in m of those exact first derivatives at the same base state (no extra
base-state solve).  The integer m* is then found among the integers around
m_c, each d_w(k) by Newton in delta (lambda(delta, k) = 0, exact
lambda_delta), widened until the minimum over integers is interior to the
computed set; a minimum at an end of the searched modes is flagged
(``edge``), never reported as converged.  Finally lambda_min(d_w, k) > 0 is
confirmed for every other searched mode k at the threshold state: a mode
that would go unstable earlier restarts the search from it.

A cold search starts on the small-lift plate at ``delta_lo`` with the middle
of the searched modes and steps towards its neutral point by safeguarded
Newton steps in delta (``pathfollow.safeguarded_newton``: at most the
factor ``max_step`` at a time, bisection once a sign change is bracketed),
up to ``delta_max``.  Base states are
continued along delta with the exact tangent as predictor.  When the base
state is no longer resolved at N_base (tail above basestates.BASE_TAIL_TOL)
the search is repeated with N_base raised by 3/2, up to ``N_base_max``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import basestates as bs
from basestates import BaseState, Problem
from basestates.contact import LiftOff
from basestates.continuation import PLATE_RATIO
from basestates.state import Unresolved
from pathfollow import (NewtonError, NoRoot, Point, natural, quadratic_enough, safeguard,
                        safeguarded_newton)

from .operator import assemble
from .sensitivity import eigenvalue_derivative, left_vector, pencil_derivative, tangent
from .settings import MIN_MODE, Settings
from .spectrum import Eigenpair, lambda_min, smallest_of

__all__ = ["Evaluation", "Neutral", "Family", "NoInstability", "evaluate",
           "derivatives_of", "neutral_delta", "neutral_minimum", "search"]

#: central-difference step in m of the exact first derivatives (second row of
#: the Newton Jacobian): truncation ~ H_M^2, rounding ~ 1e-14 / H_M
H_M = 1e-3


class NoInstability(RuntimeError):
    """The mode stays stable up to the search bound."""


@dataclass(frozen=True, eq=False)
class Evaluation:
    """lambda_min at (delta, m) with its exact derivatives (None when not asked)."""

    delta: float
    m: float
    state: BaseState
    lam: float
    pair: Eigenpair
    lam_delta: float | None = None
    lam_m: float | None = None
    pencil: object = None
    y: np.ndarray | None = None
    w: np.ndarray | None = None

    @property
    def slope(self) -> float:
        """d d_w / d m along the neutral curve, -lambda_m / lambda_delta."""
        return -self.lam_m / self.lam_delta


class Family:
    """Base states of one problem at one N_base, continued along delta.

    A new state is continued (``pathfollow.natural``) from the nearest known
    state, predicted along its exact tangent dU/d delta; a failed Newton
    shortens the step.
    """

    def __init__(self, problem: Problem, settings: Settings, N_base: int, start=None):
        self.problem, self.s, self.N_base = problem, settings, N_base
        self.states: dict = {}
        self.tangents: dict = {}
        self.largest = 0.0
        if start is not None:
            self._add(start)

    def _add(self, st: BaseState) -> BaseState:
        if not st.converged:
            raise Unresolved(f"base state unresolved at d/h = {st.delta:g} with N_base = "
                             f"{self.N_base}", st.delta, self.N_base)
        self.states[st.delta] = st
        self.largest = max(self.largest, st.delta)
        return st

    def first(self, delta: float) -> BaseState:
        """The state at delta by continuation from the small-lift plate (as the sweep)."""
        return self._add(bs.branch(self.problem, [delta], N=self.N_base,
                                   max_ratio=PLATE_RATIO)[0])

    def reach(self, delta: float) -> BaseState:
        """The state at delta by continuation up from the largest known state
        below it (from the small-lift plate, as the sweep, when there is none)."""
        below = [d for d in self.states if d <= delta]
        start = max(below) if below else self.first(min(self.s.delta_lo, delta)).delta
        return self._continue(self.states[start], delta)

    def tangent(self, st: BaseState) -> np.ndarray:
        if st.delta not in self.tangents:
            self.tangents[st.delta] = tangent(st)
        return self.tangents[st.delta]

    def at(self, delta: float) -> BaseState:
        """The state at delta, continued from the nearest known state (up or down)."""
        if delta in self.states:
            return self.states[delta]
        near = min(self.states.values(), key=lambda t: abs(math.log(t.delta / delta)))
        return self._continue(near, delta)

    def _continue(self, near: BaseState, delta: float) -> BaseState:
        """``pathfollow.natural`` from ``near`` to delta: steps of at most the
        factor max_step, the exact tangent predicting the first."""
        if delta == near.delta:
            return near

        def solve(guess, d):
            st = bs.solve(self.problem, d, N=self.N_base, start=guess)
            return Point(d, st.vector, st)
        point = natural(solve, Point(near.delta, near.vector, near), [delta],
                        max_ratio=self.s.max_step, tangent=lambda p: self.tangent(p.result))[0]
        return self._add(point.result)


def evaluate(fam: Family, delta: float, m: float, derivatives=("delta", "m")) -> Evaluation:
    """lambda_min(delta, m), its eigenpair and the asked exact derivatives."""
    s = fam.s
    st = fam.at(delta)
    P = assemble(st, m, model=s.model, N=s.N)
    pair, y = smallest_of(P, s.backend)
    e = Evaluation(delta, m, st, pair.value, pair, pencil=P, y=y)
    return derivatives_of(fam, e, derivatives) if derivatives else e


def derivatives_of(fam: Family, e: Evaluation, which=("delta", "m")) -> Evaluation:
    """e with the exact lambda_delta and/or lambda_m (same state and eigenpair)."""
    s, P = fam.s, e.pencil
    w = e.w if e.w is not None else left_vector(P.lhs, P.rhs, e.lam)
    ld, lm = e.lam_delta, e.lam_m
    if "delta" in which and ld is None:
        dl, dr = pencil_derivative(e.state, e.m, s.model, s.N, dU=fam.tangent(e.state))
        ld = eigenvalue_derivative(e.lam, e.y, w, P.rhs, dl, dr)
    if "m" in which and lm is None:
        dl, dr = pencil_derivative(e.state, e.m, s.model, s.N, dm=1.0)
        lm = eigenvalue_derivative(e.lam, e.y, w, P.rhs, dl, dr)
    return Evaluation(e.delta, e.m, e.state, e.lam, e.pair, ld, lm, P, e.y, w)


@dataclass(frozen=True, eq=False)
class Neutral:
    """A converged neutral point d_w(m): ``delta`` and the last evaluation ``e``
    (at e.delta, within the last Newton correction of delta)."""

    delta: float
    e: Evaluation

    @property
    def m(self):
        return self.e.m

    @property
    def slope(self) -> float:
        return self.e.slope


def _model_step(e, prev):
    """The step to the root of a local model of lambda(delta) through e and
    the previous evaluation: lambda = a delta^(-p) - b (matching lambda and
    lambda_delta at e and lambda_delta at prev), which the stable branch
    follows closely (lambda falls like a power of d/h until the compression
    term takes over); Newton's step -lambda / lambda_delta when the model does
    not apply (no previous point, lambda_delta not falling in magnitude)."""
    step = -e.lam / e.lam_delta
    if prev is None or prev.delta == e.delta or prev.lam_delta is None \
            or not (prev.lam_delta < e.lam_delta < 0):
        return step
    p = math.log(prev.lam_delta / e.lam_delta) / math.log(e.delta / prev.delta) - 1.0
    if not p > 0:
        return step
    # scaled by delta^p (no overflow for a large p from noisy eigenvalues):
    # a delta^(-p) = -lambda_delta delta / p, the root (a / b)^(1/p)
    scaled = -e.lam_delta * e.delta / p
    b = scaled - e.lam
    if not b > 0:
        return step
    root = e.delta * (scaled / b) ** (1.0 / p)
    return root - e.delta if math.isfinite(root) and (root - e.delta) * step > 0 else step


def neutral_delta(fam: Family, m: float, delta0: float, bound: float | None = None,
                  slope: bool = True, low: float | None = None) -> Neutral:
    """d_w(m): the root of lambda_min(delta, m) = 0 by safeguarded Newton in delta.

    ``pathfollow.safeguarded_newton`` from delta0: each step is Newton's
    (exact lambda_delta) with a curvature correction (:func:`_model_step`),
    limited to the factor max_step and kept inside a bracket once one is
    known; converged when the correction is below xtol * delta, or small
    enough that the corrected point is.  ``slope``: also the exact lambda_m
    at the last evaluation (d_w'(m) = -lambda_m / lambda_delta).  Raises
    :class:`NoInstability` if the mode is still stable at ``bound`` (default
    delta_max), ValueError if it is unstable at ``low`` (the start of a cold
    search, delta_lo), RuntimeError (a NewtonError) if it does not converge.
    """
    s = fam.s

    def g(delta, prev):
        e = evaluate(fam, delta, m, ("delta",))
        if e.lam_delta < 0:
            step = _model_step(e, prev)
        else:                                  # not decreasing here: march on / back
            step = math.inf if e.lam > 0 else -0.5 * delta
        return e.lam, step, e

    try:
        root = safeguarded_newton(g, delta0, xtol=s.xtol, max_ratio=s.max_step,
                                  upper=s.delta_max if bound is None else bound, lower=low)
    except NoRoot as exc:
        if exc.side == "upper":
            raise NoInstability(f"m = {m:g} stable up to d/h = {exc.x:g}") from None
        raise ValueError(f"mode m = {m:g} is already unstable at d/h = {low:g}: "
                         "lower delta_lo") from None
    except NewtonError as exc:
        raise NewtonError(f"Newton in d/h did not converge for m = {m:g}: {exc}") from None
    return Neutral(root.x, _with_slope(fam, root.data) if slope else root.data)


def _with_slope(fam: Family, e: Evaluation) -> Evaluation:
    return derivatives_of(fam, e, ("delta", "m"))


def _second_row(fam: Family, e: Evaluation):
    """(lambda_m,delta, lambda_mm) at e: central differences in m of the exact
    lambda_delta and lambda_m, at the same base state and tangent."""
    plus = evaluate(fam, e.delta, e.m + H_M)
    minus = evaluate(fam, e.delta, e.m - H_M)
    return ((plus.lam_delta - minus.lam_delta) / (2 * H_M),
            (plus.lam_m - minus.lam_m) / (2 * H_M))


def neutral_minimum(fam: Family, e: Evaluation, m_range: tuple) -> tuple:
    """Newton on (lambda, lambda_m) = 0 from the evaluation e (both derivatives).

    Returns (m_c, d_w(m_c), d_w''(m_c), converged); converged is False when
    m_c would leave ``m_range`` (then the bound and its neutral point).
    """
    s = fam.s
    m_lo, m_hi = m_range
    row = None
    for _ in range(30):
        if row is None:
            row = np.array(_second_row(fam, e))
        else:                                           # Broyden update of the second row
            step = np.array([e.delta - last.delta, e.m - last.m])
            row = row + (e.lam_m - last.lam_m - row @ step) * step / (step @ step)
        l_md, l_mm = row
        J = np.array([[e.lam_delta, e.lam_m], [l_md, l_mm]])
        F = np.array([e.lam, e.lam_m])
        curvature = -l_mm / e.lam_delta                 # d_w'' where d_w' = 0
        d_delta, d_m = np.linalg.solve(J, -F) if curvature > 0 else (0.0, math.inf)
        if not abs(d_m) <= 1.5:
            # not convex here, or far from the minimum: a step of one mode downhill
            # along the curve, corrected onto it (neutral_delta), not Newton's
            new_m = min(max(e.m - math.copysign(1.0, e.slope), m_lo), m_hi)
            if new_m != e.m:
                d0 = min(safeguard(e.delta, e.delta + e.slope * (new_m - e.m), None, None,
                                   s.max_step), s.delta_max)
                e, row = neutral_delta(fam, new_m, d0).e, None
                continue
            d_m = new_m - e.m + math.copysign(2 * s.m_tol, -e.slope)   # at the bound
        new_m = min(max(e.m + d_m, m_lo), m_hi)
        if new_m == e.m and new_m in (m_lo, m_hi) and abs(d_m) > s.m_tol:
            try:                                        # the minimum lies beyond the bound
                n = neutral_delta(fam, new_m, e.delta)
            except NoInstability:                       # the bound itself stays stable
                return e.m, e.delta, curvature, False
            return n.m, n.delta, curvature, False
        small_m = abs(new_m - e.m) <= 0.1 * math.sqrt(s.m_tol)
        if curvature > 0 and small_m and quadratic_enough(d_delta, e.delta, s.xtol):
            return e.m + d_m, e.delta + d_delta, curvature, True
        new_delta = min(safeguard(e.delta, e.delta + d_delta, None, None, s.max_step),
                        s.delta_max)                    # the search's bound holds here too
        if new_delta == e.delta == s.delta_max and e.lam > 0:
            raise NoInstability(f"the neutral curve near m = {e.m:.3g} lies above d/h = "
                                f"{s.delta_max:g}")
        last, e = e, evaluate(fam, new_delta, new_m)
    raise NewtonError(f"Newton on the neutral curve's minimum did not converge "
                      f"(last m = {e.m:g}, d/h = {e.delta:g})")


def _integer_minimum(fam: Family, mc: float, d_c: float, curvature: float, modes: tuple,
                     known: dict, stable: set) -> int:
    """m* over the integers around m_c within ``modes`` (their Neutral points
    added to ``known``), widened until the minimum is interior to the computed
    set (or at an end of ``modes``).  An integer that stays stable up to
    delta_max is no candidate (and ends the widening on its side; it is added
    to ``stable``); raises NoInstability if every integer tried is stable."""
    allowed = set(modes)
    first = [k for k in sorted({math.floor(mc), math.ceil(mc)}) if k in allowed]
    if not first:                                  # m_c outside the searched modes
        first = [min(modes, key=lambda k: abs(k - mc))]

    def guess(k):
        near = sorted(known.values(), key=lambda q: abs(q.m - k))[:2]
        if len(near) == 2:                   # cubic Hermite through the two nearest
            a, b = near
            h = b.m - a.m
            t = (k - a.m) / h
            return ((2 * t ** 3 - 3 * t ** 2 + 1) * a.delta + (t ** 3 - 2 * t ** 2 + t) * h * a.slope
                    + (-2 * t ** 3 + 3 * t ** 2) * b.delta + (t ** 3 - t ** 2) * h * b.slope)
        if near:
            j = near[0]
            return j.delta + j.slope * (k - j.m) + 0.5 * curvature * (k - j.m) ** 2
        return d_c + 0.5 * curvature * (k - mc) ** 2

    def compute(k):
        if k not in known and k not in stable:
            d0 = min(safeguard(d_c, guess(k), None, None, fam.s.max_step), fam.s.delta_max)
            try:
                known[k] = neutral_delta(fam, k, d0)
            except NoInstability:
                stable.add(k)

    for k in first:
        compute(k)
    while True:
        if not known:
            raise NoInstability(f"the integers {sorted(stable)} around m_c = {mc:.3g} stay "
                                "stable")
        ks = sorted(set(known) | stable)
        k_star = min(known, key=lambda k: known[k].delta)
        grow = None
        if k_star == ks[0] and k_star - 1 in allowed:
            grow = k_star - 1
        elif k_star == ks[-1] and k_star + 1 in allowed:
            grow = k_star + 1
        if grow is None:
            return k_star
        compute(grow)


@dataclass(frozen=True, eq=False)
class Search:
    """What :func:`search` found (:func:`stability.find_threshold` makes the result).

    m : m*;  star : Evaluation at d_w(m*) (lambda ~ 0);  integers : {k: Neutral}
    of the integers computed;  stable : the integers proved stable up to
    delta_max;  m_c, d_c : the minimiser over real m and
    d_w(m_c);  m_c_converged;  edge : m* an end of the searched modes;
    continued : started from a guess or start;  family : the base states.
    """

    m: int
    star: Evaluation
    integers: dict
    m_c: float
    d_c: float
    m_c_converged: bool
    edge: bool
    continued: bool
    family: Family
    stable: frozenset = frozenset()


def search(problem: Problem, settings: Settings, *, start: BaseState | None = None,
           guess: tuple | None = None, N_base: int | None = None) -> Search:
    """m*, d_w and m_c of ``problem`` by Newton on the neutral curve.

    ``guess`` = (delta, m) a predicted neutral point (continuation along a
    scan; m may be None); ``start`` a neighbouring base state near its
    threshold (its delta is the guess for delta, and the Newton start of the
    base state).  Without either the search starts cold (module docstring).
    """
    s = settings
    modes = s.modes
    N = s.N_base if N_base is None else N_base
    m_range = (max(float(MIN_MODE[s.model]), modes[0] - 3.0), modes[-1] + 3.0)
    middle = 0.5 * (modes[0] + modes[-1])
    continued = False
    e = None
    fam = Family(problem, s, N)
    if guess is not None or start is not None:
        d0 = float(guess[0]) if guess is not None else start.delta
        m0 = guess[1] if guess is not None and guess[1] is not None else middle
        m0 = min(max(float(m0), m_range[0]), m_range[1])
        try:
            if start is not None:
                fam._add(bs.solve(problem, d0, N=N, start=start))
            else:
                fam.reach(d0)
            e = evaluate(fam, d0, m0)
            continued = True
        except (bs.NewtonError, LiftOff, RuntimeError):
            e = None
            fam = Family(problem, s, N)
    if e is None:
        fam.first(s.delta_lo)
        try:
            e = neutral_delta(fam, middle, s.delta_lo, low=s.delta_lo).e
        except NoInstability:               # the middle mode stays stable: another may not
            top = fam.states[fam.largest]
            lams, unresolved = {}, []
            for k in modes:                 # a mode unresolved up there is no evidence
                try:
                    lams[k] = lambda_min(top, k, s)
                except RuntimeError:
                    unresolved.append(k)
            k = min(lams, key=lams.get) if lams else None
            if k is None or lams[k] > 0:
                if unresolved:
                    raise NoInstability(
                        f"the modes {sorted(lams)} stay stable up to d/h = {top.delta:g}, "
                        f"and {unresolved} are not resolved there at N = {s.N} (raise N, "
                        "or lower delta_max)") from None
                raise
            e = neutral_delta(fam, k, s.delta_lo, low=s.delta_lo).e
    tried = set()
    while True:
        mc, d_c, curvature, ok = neutral_minimum(fam, e, m_range)
        known, stable = {}, set()
        m_star = _integer_minimum(fam, mc, d_c, curvature, modes, known, stable)
        n = known[m_star]
        star = n.e if n.delta == n.e.delta else evaluate(fam, n.delta, m_star, ())
        earlier = None
        for k in modes:
            if k in known:
                continue
            v = lambda_min(star.state, k, s)
            if v <= 0 and (earlier is None or v < earlier[1]):
                earlier = (k, v)
        if earlier is None or earlier[0] in tried:
            break
        tried.add(earlier[0])                     # another mode goes unstable first
        e = derivatives_of(fam, neutral_delta(fam, earlier[0], star.delta,
                                              low=s.delta_lo).e)
    edge = m_star in (modes[0], modes[-1])
    return Search(m=int(m_star), star=star, integers=known, m_c=float(mc), d_c=float(d_c),
                  m_c_converged=ok, edge=bool(edge), continued=continued, family=fam,
                  stable=frozenset(stable))
