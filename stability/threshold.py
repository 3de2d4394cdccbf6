"""The wrinkling threshold: m*, d_w and the per-mode d_w(m).

For each m, lambda_min(delta, m) is positive while the axisymmetric state is
stable.  The threshold d_w(m) / h is its first root in delta, m* =
argmin_m d_w(m) over the integers and d_w = d_w(m*) (docs/derivation.md
section 4; the paper's Eqs. 30-31).  :func:`find_threshold` is the entry
point for both algorithms (``Settings.method``):

* 'newton' (:mod:`stability.neutral`): Newton on the neutral curve with m
  real and exact derivatives; m_c = argmin over real m, m* among the
  integers around it.
* 'sweep' (this module): every mode bracketed on a geometric grid of
  continued base states and rooted by Brent's method
  (scipy.optimize.brentq), each base state solved by Newton from the
  nearest grid neighbour; m_c is the vertex of the parabola through the
  three modes around m*.

Newton's iterates in delta may step beyond the lift where the sheet lifts
off (the detachment radius reaching the edge) although a mode goes unstable
below it, and a Newton solve of the search may fail where the sweep's march
would not; the search then hands over to the sweep, which marches up from
the plate and says which comes first (``ThresholdResult.fallback`` says why).

A minimum at an end of the searched modes is flagged (``edge``) and never
``converged``: the true m* may lie beyond.

At the threshold the result is checked twice (``Settings.check``): the
eigenvalue at 3N/2 must confirm the one at N (eigentools' drift ratio), and
d_w(m*) recomputed at 3N/2 (and 3 N_base/2) gives the relative resolution
change.  A check not run is None, never a passing number.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

import basestates as bs
from basestates import BaseState, Problem
from harness.blas import single_threaded
from pathfollow import Found, NewtonError, Point, bracketed_root, natural_path
from basestates.contact import LiftOff
from basestates.continuation import MAX_RATIO, PLATE_RATIO
from harness.jsonable import jsonable
from basestates.state import Unresolved
from . import eigen
from . import neutral
from .operator import assemble
from .settings import Settings, SettingsView
from .spectrum import Eigenpair, lambda_min, smallest, smallest_of

__all__ = ["ModeThreshold", "ThresholdResult", "lambda_min", "find_threshold"]


@dataclass(frozen=True)
class ModeThreshold:
    """d_w(m) / h of one computed mode; ``None`` when the search proved it
    stable up to ``stable_to`` (d/h).  A mode that was not computed is not
    in ``ThresholdResult.modes`` at all."""

    m: int
    d_w_over_h: float | None
    stable_to: float | None = None

    def __post_init__(self):
        if (self.d_w_over_h is None) == (self.stable_to is None):
            raise ValueError(f"ModeThreshold m = {self.m}: give d_w_over_h (unstable) or "
                             "stable_to (proved stable up to there), not both or neither")


@dataclass(frozen=True, eq=False)
class ThresholdResult(SettingsView):
    """The wrinkling threshold of one problem.

    Attributes
    ----------
    problem : Problem
    m : int                 the first unstable mode m*
    d_w_over_h : float      d_w / h = d_w(m*) / h
    modes : tuple of ModeThreshold, the per-mode curve d_w(m)
    eigenpair : Eigenpair   lambda, f(x) (and phi) of m* at threshold
    base_state : BaseState  the base state at threshold
    settings : Settings     how it was computed
    drift : float or None   drift ratio of lambda_min(m*) between N and 3N/2
                            (None: not checked)
    resolution_change : float or None  |d_w(3N/2) - d_w(N)| / d_w(N) (None: not checked)
    m_continuous : float    minimiser m_c of d_w(m) over real m (method
                            'newton': converged on the neutral curve; 'sweep':
                            the parabola through the three modes around m*)
    delta_searched : float  the largest d/h examined: a mode with d_w_over_h None
                            is stable at least up to there
    continued : bool        the search started from ``start`` / ``guess``
                            (False: from the plate)
    edge : bool             m* is an end of the searched modes: the minimum
                            may lie beyond them (then never ``converged``)
    d_w_continuous : float or None  d_w(m_c) / h (method 'newton')
    d_star_over_h : float or None  d*/h, where the slip front of the loading
                            branch reaches the edge (0: slides from the start;
                            None: not found, see ``d_star_note``)
    d_star_note : str       why d* was not found ('' when it was)
    fallback : str          why method 'newton' handed over to the sweep ('' when
                            it did not; ``settings.method`` is then 'sweep')
    """

    problem: Problem
    m: int
    d_w_over_h: float
    modes: tuple
    eigenpair: Eigenpair = field(repr=False)
    base_state: BaseState = field(repr=False)
    settings: Settings = field(default_factory=Settings)
    drift: float | None = None
    resolution_change: float | None = None
    m_continuous: float = 0.0
    delta_searched: float = 0.0
    continued: bool = False
    edge: bool = False
    d_w_continuous: float | None = None
    d_star_over_h: float | None = None
    d_star_note: str = ""
    fallback: str = ""

    @property
    def checked(self) -> bool:
        """The resolution check was run (``Settings.check``)."""
        return self.drift is not None

    @property
    def converged(self) -> bool | None:
        """False if the base state is unresolved or m* is an edge of the
        searched modes; None if the resolution check was not run (not
        checked); else whether the drift ratio and the N -> 3N/2 change of
        d_w are below their tolerances."""
        if not self.base_state.converged or self.edge:
            return False
        if not self.checked:
            return None
        return bool(self.drift < self.settings.drift_tol
                    and self.resolution_change < self.settings.resolution_tol)

    def to_dict(self) -> dict:
        """JSON-ready (infinity as "inf"); the headline (model, backend, N, m,
        d_w_over_h) comes last, so that the end of a long line still shows it."""
        p = self.problem
        return jsonable(dict(
            modes=[dict(m=t.m, d_w_over_h=t.d_w_over_h, stable_to=t.stable_to)
                   for t in self.modes],
            nu=p.nu, x0=p.x0, A=p.A, tau=p.tau, slip=p.slip,
            slip_front_over_lg=self.base_state.slip_front_over_lg,
            complete_slip=self.base_state.complete_slip,
            R_over_lg=self.base_state.X, F_tilde=self.base_state.F,
            drift=self.drift, resolution_change=self.resolution_change,
            delta_searched=self.delta_searched, continued=self.continued,
            checked=self.checked, converged=self.converged, N_base=self.N_base,
            N_base_used=self.base_state.N, method=self.method, edge=self.edge,
            d_w_continuous=self.d_w_continuous, d_star_over_h=self.d_star_over_h,
            fallback=self.fallback or None, m_continuous=self.m_continuous, model=self.model, backend=self.backend,
            N=self.N, m=self.m, d_w_over_h=self.d_w_over_h))


def _grid(delta_lo, delta_hi, ratio):
    n = max(2, int(math.ceil(math.log(delta_hi / delta_lo) / math.log(ratio))) + 1)
    return np.geomspace(delta_lo, delta_hi, n)


def _root(problem, m, bracket, settings, states=None):
    """First root of lambda_min(delta, m) in the bracket ((state_lo, lam_lo), (state_hi, lam_hi)).

    Brent's method; the bracket's end values are known from the sweep, and every
    base state is solved by Newton from a secant prediction through the two
    nearest states already computed (``states``, shared between modes).
    """
    (lo, lam_lo), (hi, lam_hi) = bracket
    states = {} if states is None else states
    states.setdefault(lo.delta, lo)
    states.setdefault(hi.delta, hi)
    known = {lo.delta: lam_lo, hi.delta: lam_hi}
    N_base = settings.N_base

    def g(delta):
        if delta in known:
            return known[delta]
        near = sorted((s for s in states.values() if s.N == N_base),
                      key=lambda s: abs(s.delta - delta))[:2]
        if len(near) == 2:
            a, b = near
            start = a.vector + (b.vector - a.vector) * (delta - a.delta) / (b.delta - a.delta)
        else:
            start = near[0] if near else lo
        st = bs.solve(problem, delta, N=N_base, start=start)
        states[delta] = st
        return lambda_min(st, m, settings)

    root = bracketed_root(g, lo.delta, hi.delta, xtol=settings.xtol * lo.delta,
                          rtol=4 * np.finfo(float).eps)
    return root.x, states


def _parabola_min(modes, values):
    """Vertex of the parabola through three (m, d_w) points around the minimum."""
    (m0, m1, m2), (y0, y1, y2) = modes, values
    den = (m0 - m1) * (m0 - m2) * (m1 - m2)
    a = (m2 * (y1 - y0) + m1 * (y0 - y2) + m0 * (y2 - y1)) / den
    b = (m2 ** 2 * (y0 - y1) + m1 ** 2 * (y2 - y0) + m0 ** 2 * (y1 - y2)) / den
    return float(-b / (2 * a)) if a > 0 else float(m1)


def _first_state(problem, settings, start):
    """The first grid state (every mode stable there), the grid above it,
    whether it was continued from ``start``, and lambda_min per mode there."""
    s = settings
    modes = s.modes
    if start is not None:
        d0 = 0.9 * min(start.delta, s.delta_max)
        try:
            st = bs.solve(problem, d0, N=s.N_base, start=start)
            for _ in range(8):
                lam = {m: lambda_min(st, m, s) for m in modes}
                if all(v > 0 for v in lam.values()):
                    return st, _grid(d0, s.delta_max, s.ratio), True, lam
                d0 *= 0.8
                st = bs.solve(problem, d0, N=s.N_base, start=st)
        except (bs.NewtonError, LiftOff):
            pass        # too far from the neighbour: start afresh (result.continued = False)
    st = bs.branch(problem, [s.delta_lo], N=s.N_base, max_ratio=PLATE_RATIO)[0]
    lam = {m: lambda_min(st, m, s) for m in modes}
    unstable = [m for m in modes if lam[m] <= 0]
    if unstable:
        raise ValueError(f"modes {unstable} are already unstable at d/h = {s.delta_lo:g}: "
                         "lower delta_lo")
    return st, _grid(s.delta_lo, s.delta_max, s.ratio), False, lam


def _drift(base, base2, m, settings, fine, value, P1=None):
    """eigentools' drift ratio of the eigenvalue ``value`` between the pencil
    about ``base`` at (N, settings) and about ``base2`` at the refined N, and
    the refined pencil (for reuse)."""
    P1 = assemble(base, m, model=settings.model, N=settings.N) if P1 is None else P1
    P2 = assemble(base2, m, model=settings.model, N=fine.N)
    v1 = eigen.solve(P1.lhs, P1.rhs).values
    v2 = eigen.solve(P2.lhs, P2.rhs).values
    j = int(np.argmin(np.abs(v1 - value)))
    return float(eigen.drift(v1, v2)[j]), P2


def _check(problem, settings, m_star, d_w, base, pair, bracket):
    """(drift ratio, relative change of d_w) between (N, N_base) and 3/2 of both."""
    fine = settings.refined()
    base2 = bs.solve(problem, d_w, N=fine.N_base, start=base)
    drift, _ = _drift(base, base2, m_star, settings, fine, pair.value)
    ends = [bs.solve(problem, s.delta, N=fine.N_base, start=s) for s in bracket]
    bracket2 = [(s, lambda_min(s, m_star, fine)) for s in ends]
    d_w2, _ = _root(problem, m_star, bracket2, fine)
    return drift, abs(d_w2 - d_w) / d_w


@single_threaded
def find_threshold(problem: Problem, settings: Settings | None = None, *,
                   start: BaseState | None = None, guess: tuple | None = None,
                   progress=None, **overrides) -> ThresholdResult:
    """Wrinkling threshold of ``problem`` (see module docstring).

    Parameters
    ----------
    problem : basestates.Problem
    settings : Settings, optional
        How to compute it (model, backend, N, N_base, modes, check, the
        bracketing grid); default :data:`stability.settings.DEFAULTS`.
    start : basestates.BaseState, optional
        A base state of a neighbouring problem near its threshold (its
        ``delta`` is taken as that threshold): continuation along a scanned
        parameter.  The search starts just below that d/h from that state
        instead of from the small-lift plate, after checking that every mode
        is still stable there; ``result.continued`` says whether it could.
    guess : (delta, m), optional
        method 'newton': a predicted neutral point (d/h, m_c), e.g. the secant
        through the previous points of a scan; m may be None.
    progress : callable(delta), called after each grid point (method 'sweep')
    **overrides : fields of Settings replaced for this call, e.g.
        ``find_threshold(problem, modes=range(4, 12), check=False)``.
    """
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a basestates.Problem (e.g. Problem(nu=0.47, "
                        f"x0=0.3)), got {type(problem).__name__}")
    s = Settings.make(settings, **overrides)
    eigen.require_backend(s.backend)
    guess = _checked_guess(guess)
    if s.method == "newton":
        try:
            return _newton(problem, s, start, guess)
        except HandOver as exc:              # the sweep decides (module docstring)
            res = _sweep(problem, s.with_(method="sweep"), None, progress)
            return replace(res, fallback=f"method 'newton' {exc}; the sweep found the "
                                         "threshold")
    return _sweep(problem, s, start, progress)


def _checked_guess(guess):
    """``guess`` as (d/h, m or None), refused by name unless d/h is a finite
    number > 0 and m a finite number or None (a guess that is only far off
    is no error: the search then starts cold, ``result.continued`` False)."""
    if guess is None:
        return None
    how = ("give (d/h, m): a predicted neutral point, d/h finite and > 0, m a number or "
           "None, e.g. guess=(16.8, 7.2)")
    try:
        d, m = guess
        d = float(d)
        m = None if m is None else float(m)
    except (TypeError, ValueError):
        raise ValueError(f"guess = {guess!r}: {how}") from None
    if not (math.isfinite(d) and d > 0) or (m is not None and not math.isfinite(m)):
        raise ValueError(f"guess = {guess!r}: {how}")
    return d, m


def _sweep_grid(problem, s, first, deltas, first_lam, progress):
    """The sweep's march up the grid ``deltas`` from ``first``: one
    ``pathfollow.natural_path`` (steps of at most MAX_RATIO, a failed Newton
    shortening the step), lambda_min of every pending mode watched at each
    grid point by an event that records the brackets (stable below, unstable
    above) and ends the march when every mode is bracketed or the grid
    passes ``span`` times the lowest bracket.  Returns (the grid states, the
    brackets {m: ((state, lambda), (state, lambda))}, why the march stopped
    if it stopped short)."""
    grid = set(deltas[1:])
    after = dict(zip(deltas, deltas[1:]))
    pending, brackets, grid_states = set(s.modes), {}, [first]
    last = {"lam": first_lam, "stopped": f"the bound delta_max = {s.delta_max:g} (--d-max)"}

    def solve(guess, d):
        st = bs.solve(problem, d, N=s.N_base, start=guess)
        return Point(d, st.vector, st)

    def watch(a, b):
        if b.p not in grid:                 # a shortened step: not a grid point
            return None
        st, prev = b.result, grid_states[-1]
        if not st.converged:                # N_base no longer resolves the base state
            last["stopped"] = (f"the base state, unresolved at d/h = {b.p:g} with N_base = "
                               f"{s.N_base} (raise --N-base, or use method='newton', which "
                               "raises it itself)")
            return Found("unresolved", b.p, None, last["stopped"], True)
        lam = {m: lambda_min(st, m, s) for m in pending}
        for m in list(pending):
            if lam[m] <= 0:
                brackets[m] = ((prev, last["lam"][m]), (st, lam[m]))
                pending.discard(m)
        last["lam"] = lam
        grid_states.append(st)
        if progress:
            progress(b.p)
        d_next = after.get(b.p)
        if not pending or d_next is None or (
                brackets and d_next > s.span * min(b[1][0].delta for b in brackets.values())):
            return Found("bracketed", b.p, None, "", True)
        return None

    try:
        path = natural_path(solve, Point(first.delta, first.vector, first), deltas[1:],
                            max_ratio=MAX_RATIO, events=[watch])
        if path.error is not None:
            d = after.get(grid_states[-1].delta, grid_states[-1].delta)
            last["stopped"] = f"a base-state Newton failure at d/h = {d:g}"
    except LiftOff:                         # the search ends here (result.delta_searched)
        d = after.get(grid_states[-1].delta, grid_states[-1].delta)
        last["stopped"] = _lift_off(problem, f" between d/h = {grid_states[-1].delta:.4g} "
                                             f"and {d:.4g}")
    return grid_states, brackets, last["stopped"]


def _sweep(problem, s, start, progress) -> ThresholdResult:
    """Today's algorithm: bracket every mode on the grid, Brent's roots."""
    first, deltas, continued, prev_lam = _first_state(problem, s, start)
    grid_states, brackets, stopped = _sweep_grid(problem, s, first, deltas, prev_lam,
                                                 progress)
    prev_state = grid_states[-1]
    roots, states = {}, {}
    for m, bracket in sorted(brackets.items()):
        roots[m] = _root(problem, m, bracket, s, states)
    searched = prev_state.delta
    if not roots:
        raise RuntimeError(f"no mode of {s.modes[0]}..{s.modes[-1]} goes unstable below "
                           f"d/h = {searched:g}; the search ended at {stopped}")
    # a mode that did not go unstable is stable up to where the grid got (proved)
    table = tuple(ModeThreshold(m, roots[m][0]) if m in roots else
                  ModeThreshold(m, None, float(searched)) for m in s.modes)
    m_star = min(roots, key=lambda m: roots[m][0])
    d_w, cache = roots[m_star]
    (lo_star, _), (hi_star, _) = brackets[m_star]
    base = cache.get(d_w) or bs.solve(problem, d_w, N=s.N_base, start=lo_star)
    pair = smallest(base, m_star, model=s.model, N=s.N, backend=s.backend)
    drift = change = None
    if s.check:
        drift, change = _check(problem, s, m_star, d_w, base, pair, (lo_star, hi_star))
    mc = float(m_star)
    i = s.modes.index(m_star)
    if 0 < i < len(s.modes) - 1 and all(s.modes[k] in roots for k in (i - 1, i, i + 1)):
        trio = s.modes[i - 1:i + 2]
        mc = _parabola_min(trio, [roots[k][0] for k in trio])
    d_star, note = _onset(problem, grid_states + list(states.values()), s.N_base)
    return ThresholdResult(problem=problem, m=m_star, d_w_over_h=float(d_w), modes=table,
                           eigenpair=pair, base_state=base, settings=s, drift=drift,
                           resolution_change=change, m_continuous=mc,
                           delta_searched=float(searched), continued=continued,
                           edge=m_star in (s.modes[0], s.modes[-1]), d_star_over_h=d_star,
                           d_star_note=note)


# ------------------------------------------------------------- newton ----

def _onset(problem, states, N):
    """(d*/h, '') from the states of the search (basestates.slip_onset), or
    (None, why) when it is not found."""
    try:
        return bs.slip_onset(problem, N=N, states=states), ""
    except ValueError as exc:
        return None, str(exc)


def _lift_off(problem, where: str = "") -> str:
    """Why a search ended where the lifted disk reached the sheet edge."""
    return (f"lift-off: the detachment radius reaches the edge a/l_g = {problem.A:.4g}"
            f"{where}, before any searched mode goes unstable (a sheet this small "
            "buckles globally first, the paper's Type II, Eq. 38)")


class HandOver(RuntimeError):
    """The Newton search cannot go on where the sweep may (see find_threshold):
    an iterate past lift-off, or a Newton solve that did not converge."""


def _newton_search(problem, s, start, guess):
    """neutral.search, with N_base raised by 3/2 while the base state is unresolved."""
    N = s.N_base
    while True:
        try:
            return neutral.search(problem, s, start=start, guess=guess, N_base=N)
        except Unresolved as exc:
            if N >= s.N_base_max:
                raise RuntimeError(
                    f"the base state is not resolved at d/h = {exc.delta:g} even with "
                    f"N_base = {N} (N_base_max = {s.N_base_max}): raise N_base_max, or "
                    f"lower delta_max (--d-max, now {s.delta_max:g})") from None
            N = min(s.N_base_max, (3 * N) // 2)
        except neutral.NoInstability as exc:
            raise RuntimeError(
                f"no mode of {s.modes[0]}..{s.modes[-1]} goes unstable below d/h = "
                f"{s.delta_max:g}: the bound delta_max (--d-max on the command line); "
                f"raise it ({exc})") from None
        except LiftOff as exc:
            # Newton's iterates may step beyond the lift where the sheet lifts off
            # although a mode goes unstable below it: the sweep decides
            raise HandOver(f"stepped past lift-off ({exc})") from None
        except NewtonError as exc:
            raise HandOver(f"did not converge ({exc})") from None


def _newton_check(problem, s, found):
    """(drift ratio, relative change of d_w) between (N, N_base) and 3/2 of both,
    at m*.  d_w(m*) at the finer resolution is one Newton step from d_w with the
    coarse lambda_delta: the change is ~1e-8, so the step's error (quadratic in
    it, and of relative order of the lambda_delta change) is far below it."""
    star, m = found.star, found.m
    fine = s.refined()
    base2 = bs.solve(problem, star.delta, N=(3 * star.state.N) // 2, start=star.state)
    drift, P2 = _drift(star.state, base2, m, s, fine, star.pair.value, star.pencil)
    lam2 = smallest_of(P2, s.backend)[0].value
    lam_delta = neutral.derivatives_of(found.family, star, ("delta",)).lam_delta
    return drift, abs(lam2 / lam_delta) / star.delta


def _newton_table(found, s):
    """d_w(k) for every searched mode, each by Newton in delta from the
    nearest computed neighbour's tangent along the curve; a mode still stable
    at span x d_w is None (stable), as in the sweep."""
    known = dict(found.integers)
    fam, d_w = found.family, found.star.delta
    out = {}
    for k in sorted(s.modes, key=lambda k: abs(k - found.m)):
        if k in known:
            out[k] = known[k].delta
            continue
        near = min(known.values(), key=lambda q: abs(q.m - k))
        d0 = near.delta + near.slope * (k - near.m)
        d0 = min(max(d0, near.delta / s.max_step), near.delta * s.max_step)
        try:
            known[k] = neutral.neutral_delta(fam, k, d0, bound=s.span * d_w)
            out[k] = known[k].delta
        except neutral.NoInstability:
            out[k] = None
    return tuple(ModeThreshold(k, float(out[k])) if out[k] is not None else
                 ModeThreshold(k, None, float(s.span * d_w)) for k in s.modes)


def _newton(problem, s, start, guess) -> ThresholdResult:
    found = _newton_search(problem, s, start, guess)
    if s.table:
        table = _newton_table(found, s)
    else:
        # the integers computed around m_c: unstable ones, and those proved
        # stable up to delta_max; every other mode was not computed
        table = tuple(sorted([ModeThreshold(k, float(found.integers[k].delta))
                              for k in found.integers]
                             + [ModeThreshold(k, None, float(s.delta_max))
                                for k in found.stable], key=lambda t: t.m))
    drift = change = None
    if s.check:
        drift, change = _newton_check(problem, s, found)
    star = found.star
    d_star, note = _onset(problem, found.family.states.values(), star.state.N)
    return ThresholdResult(problem=problem, m=found.m, d_w_over_h=float(star.delta),
                           modes=table, eigenpair=star.pair, base_state=star.state,
                           settings=s, drift=drift, resolution_change=change,
                           m_continuous=found.m_c, delta_searched=float(found.family.largest),
                           continued=found.continued, edge=found.edge,
                           d_w_continuous=found.d_c, d_star_over_h=d_star,
                           d_star_note=note)
