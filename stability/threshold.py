"""The wrinkling threshold: d_w(m) for each mode, m* and d_w.

For each m, lambda_min(delta, m) is positive while the axisymmetric state is
stable.  The threshold d_w(m) / h is its first root in delta, found by
bracketing on a geometric grid of continued base states and then Brent's
method (scipy.optimize.brentq) with each base state solved by Newton from the
nearest grid neighbour.  m* = argmin_m d_w(m) and d_w = d_w(m*)
(physics.md section 4).

At the threshold the result is checked twice: the eigenvalue at 3N/2 must
confirm the one at N (eigentools' drift ratio), and d_w(m*) recomputed at 3N/2
(and base N at 3/2 its value) gives the relative resolution change.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

import basestates as bs
from basestates import BaseState, Problem
from basestates.blas import single_threaded
from basestates.contact import LiftOff
from . import eigen
from .operator import DEFAULT_MODEL, assemble
from .spectrum import DRIFT_TOL, Eigenpair, smallest

__all__ = ["ModeThreshold", "ThresholdResult", "lambda_min", "threshold", "DEFAULT_MODES",
           "mode_curve"]

DEFAULT_MODES = tuple(range(2, 15))



@dataclass(frozen=True)
class ModeThreshold:
    """d_w(m) / h of one mode; ``None`` when it does not go unstable below delta_max."""

    m: int
    d_w_over_h: float | None


@dataclass(frozen=True, eq=False)
class ThresholdResult:
    """The wrinkling threshold of one problem.

    Attributes
    ----------
    m : int                 the first unstable mode m*
    d_w_over_h : float      d_w / h = d_w(m*) / h
    modes : tuple of ModeThreshold, the per-mode curve d_w(m)
    eigenpair : Eigenpair   lambda, f(x) (and phi) of m* at threshold
    base_state : BaseState  the base state at threshold
    model, backend, N, N_base
    drift : float           drift ratio of lambda_min(m*) between N and 3N/2
    resolution_change : float  |d_w(3N/2) - d_w(N)| / d_w(N), NaN-free (0 if unchecked)
    m_continuous : float    minimiser of d_w(m) over real m (parabola through
                            the three modes around m*)
    delta_searched : float  the largest d/h examined: a mode with d_w_over_h None
                            is stable at least up to there
    continued : bool        the search started from ``hint`` (False: from the plate)
    """

    problem: Problem
    m: int
    d_w_over_h: float
    modes: tuple
    eigenpair: Eigenpair = field(repr=False)
    base_state: BaseState = field(repr=False)
    model: str = DEFAULT_MODEL
    backend: str = "dense"
    N: int = 48
    N_base: int = 96
    drift: float = 0.0
    resolution_change: float = 0.0
    m_continuous: float = 0.0
    delta_searched: float = 0.0
    continued: bool = False

    checked: bool = True

    @property
    def converged(self) -> bool:
        """Base state resolved and, when ``checked``, the drift ratio and the
        N -> 3N/2 change of d_w below their tolerances (1e-5, 1e-4).  With
        ``check=False`` only the base state and the eigenfunction tails are
        tested; ``checked`` says which."""
        return bool(self.drift < DRIFT_TOL and self.resolution_change < 1e-4
                    and self.base_state.converged)

    def to_dict(self) -> dict:
        """JSON-ready; the headline (model, backend, N, m, d_w_over_h) comes last,
        so that the end of a long line still shows it."""
        p = self.problem
        return dict(modes=[dict(m=t.m, d_w_over_h=t.d_w_over_h) for t in self.modes],
                    nu=p.nu, x0=p.x0, A=None if math.isinf(p.A) else p.A, tau=p.tau,
                    R_over_lg=self.base_state.X, F_tilde=self.base_state.F,
                    drift=self.drift, resolution_change=self.resolution_change,
                    delta_searched=self.delta_searched, continued=self.continued,
                    checked=self.checked, converged=self.converged, N_base=self.N_base,
                    m_continuous=self.m_continuous, model=self.model, backend=self.backend,
                    N=self.N, m=self.m, d_w_over_h=self.d_w_over_h)


def lambda_min(base: BaseState, m: int, model=DEFAULT_MODEL, N=48, backend="dense", **kw) -> float:
    """The smallest resolved eigenvalue of mode m about ``base``."""
    return smallest(base, m, model=model, N=N, backend=backend, **kw).value


def _grid(delta_lo, delta_hi, ratio):
    n = max(2, int(math.ceil(math.log(delta_hi / delta_lo) / math.log(ratio))) + 1)
    return np.geomspace(delta_lo, delta_hi, n)


@single_threaded
def mode_curve(problem: Problem, modes=DEFAULT_MODES, deltas=None, model=DEFAULT_MODEL, N=48,
               N_base=96, backend="dense"):
    """lambda_min(delta, m) on a grid: (deltas, states, array [len(deltas), len(modes)])."""
    if deltas is None:
        deltas = _grid(2.0, 40.0, 1.15)
    states = bs.continuation(problem, deltas, n=N_base)
    lam = np.array([[lambda_min(s, m, model, N, backend) for m in modes] for s in states])
    return np.asarray(deltas), states, lam


def _root(problem, m, bracket, model, N, N_base, backend, xtol, states=None):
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

    def g(delta):
        if delta in known:
            return known[delta]
        near = sorted((s for s in states.values() if s.N == N_base),
                      key=lambda s: abs(s.delta - delta))[:2]
        if len(near) == 2:
            a, b = near
            guess = a.vector + (b.vector - a.vector) * (delta - a.delta) / (b.delta - a.delta)
        else:
            guess = near[0] if near else lo
        st = bs.from_guess(problem, delta, guess, n=N_base)
        states[delta] = st
        return lambda_min(st, m, model, N, backend)

    root = brentq(g, lo.delta, hi.delta, xtol=xtol * lo.delta, rtol=4 * np.finfo(float).eps,
                  maxiter=100)
    return root, states


def _parabola_min(modes, values):
    """Vertex of the parabola through three (m, d_w) points around the minimum."""
    (m0, m1, m2), (y0, y1, y2) = modes, values
    den = (m0 - m1) * (m0 - m2) * (m1 - m2)
    a = (m2 * (y1 - y0) + m1 * (y0 - y2) + m0 * (y2 - y1)) / den
    b = (m2 ** 2 * (y0 - y1) + m1 ** 2 * (y2 - y0) + m0 ** 2 * (y1 - y2)) / den
    return float(-b / (2 * a)) if a > 0 else float(m1)


def _start(problem, modes, model, N, N_base, backend, delta_lo, delta_max, ratio, hint):
    """The first grid state (every mode stable there) and the grid above it."""
    if hint is not None:
        d0 = 0.9 * min(hint.d_w_over_h, delta_max)
        try:
            st = bs.from_guess(problem, d0, hint.base_state, n=N_base)
            for _ in range(8):
                lam = {m: lambda_min(st, m, model, N, backend) for m in modes}
                if all(v > 0 for v in lam.values()):
                    return st, _grid(d0, delta_max, ratio), True, lam
                d0 *= 0.8
                st = bs.from_guess(problem, d0, st, n=N_base)
        except (bs.NewtonError, LiftOff):
            pass        # too far from the neighbour: start afresh (result.continued = False)
    st = bs.continuation(problem, [delta_lo], n=N_base, max_ratio=3.0)[0]   # easy plate regime
    lam = {m: lambda_min(st, m, model, N, backend) for m in modes}
    unstable = [m for m in modes if lam[m] <= 0]
    if unstable:
        raise ValueError(f"modes {unstable} are already unstable at d/h = {delta_lo:g}: "
                         "lower delta_lo")
    return st, _grid(delta_lo, delta_max, ratio), False, lam


@single_threaded
def threshold(problem: Problem, modes=DEFAULT_MODES, model: str = DEFAULT_MODEL, N: int = 48,
              N_base: int = 96, backend: str = "dense", delta_lo: float = 2.0,
              delta_max: float = 60.0, ratio: float = 1.15, xtol: float = 1e-10,
              span: float = 2.0, hint: "ThresholdResult | None" = None,
              check: bool = True, progress=None) -> ThresholdResult:
    """Wrinkling threshold of ``problem`` (see module docstring).

    Parameters
    ----------
    modes : iterable of int, the azimuthal wavenumbers to test
    model : 'paper' (Eq. 29) or 'coupled' (full linearisation)
    N, N_base : Chebyshev points of the perturbation and of the base state
    backend : 'dense', 'sparse' or 'slepc'
    delta_lo, delta_max : the bracket grid in d / h
    span : modes still stable at span x (first threshold) or at delta_max get
        d_w_over_h = None (the low modes m = 2, 3 may never go unstable)
    check : recompute the threshold at 3N/2 and 3 N_base/2 (resolution check)
    hint : the threshold of a neighbouring problem (continuation along a
        scanned parameter); only its ``d_w_over_h`` and ``base_state`` are used.
        The search starts just below that d_w from that base state instead of
        from the small-lift plate, after checking that every mode is still
        stable there; ``result.continued`` says whether it could.
    progress : callable(delta), called after each grid point
    """
    modes = tuple(int(m) for m in modes)
    if not modes:
        raise ValueError("modes is empty")
    for m in modes:
        if m < 0:
            raise ValueError(f"m = {m}: the azimuthal wavenumber must be >= 0")
    first, deltas, continued, prev_lam = _start(problem, modes, model, N, N_base, backend,
                                                delta_lo, delta_max, ratio, hint)
    pending = set(modes)
    prev_state = first
    brackets = {}
    for d in deltas[1:]:
        if not pending or (brackets and d > span * min(b[1][0].delta for b in brackets.values())):
            break
        try:
            st = bs.from_guess(problem, d, prev_state, n=N_base) if d / prev_state.delta < 1.31 \
                else bs.continuation(problem, [d], n=N_base, start=prev_state)[-1]
        except (bs.NewtonError, LiftOff):   # the sheet lifts off (small a) or Newton fails:
            break                           # the search ends here (result.delta_searched)
        if not st.converged:                # N_base no longer resolves the base state
            break
        lam = {m: lambda_min(st, m, model, N, backend) for m in pending}
        for m in list(pending):
            if lam[m] <= 0:
                brackets[m] = ((prev_state, prev_lam[m]), (st, lam[m]))
                pending.discard(m)
        prev_state, prev_lam = st, lam
        if progress:
            progress(d)
    roots, states = {}, {}
    for m, bracket in sorted(brackets.items()):
        roots[m] = _root(problem, m, bracket, model, N, N_base, backend, xtol, states)
    searched = prev_state.delta
    if not roots:
        raise RuntimeError(f"no mode of {modes} goes unstable below d/h = {searched:g} "
                           f"(delta_max = {delta_max:g}; the base state needs more than "
                           f"N_base = {N_base} points beyond): raise delta_max or N_base")
    table = tuple(ModeThreshold(m, roots[m][0] if m in roots else None) for m in modes)
    m_star = min(roots, key=lambda m: roots[m][0])
    d_w, cache = roots[m_star]
    (lo_star, _), (hi_star, _) = brackets[m_star]
    base = cache.get(d_w) or bs.from_guess(problem, d_w, lo_star, n=N_base)
    pair = smallest(base, m_star, model=model, N=N, backend=backend)
    drift = res_change = 0.0
    if check:
        N2, Nb2 = (3 * N) // 2, (3 * N_base) // 2
        base2 = bs.from_guess(problem, d_w, base, n=Nb2)
        from .eigen import drift as _drift
        P1 = assemble(base, m_star, model=model, N=N)
        P2 = assemble(base2, m_star, model=model, N=N2)
        v1 = eigen.solve(P1.A, P1.B).values
        v2 = eigen.solve(P2.A, P2.B).values
        j = int(np.argmin(np.abs(v1 - pair.value)))
        drift = float(_drift(v1, v2)[j])
        ends = [bs.from_guess(problem, s.delta, s, n=Nb2) for s in (lo_star, hi_star)]
        bracket2 = [(s, lambda_min(s, m_star, model, N2, backend)) for s in ends]
        d_w2, _ = _root(problem, m_star, bracket2, model, N2, Nb2, backend, xtol)
        res_change = abs(d_w2 - d_w) / d_w
    mc = float(m_star)
    i = modes.index(m_star)
    if 0 < i < len(modes) - 1 and all(modes[k] in roots for k in (i - 1, i, i + 1)):
        trio = modes[i - 1:i + 2]
        mc = _parabola_min(trio, [roots[k][0] for k in trio])
    return ThresholdResult(problem=problem, m=m_star, d_w_over_h=float(d_w), modes=table,
                           eigenpair=pair, base_state=base, model=model, backend=backend,
                           N=N, N_base=N_base, drift=drift, resolution_change=res_change,
                           m_continuous=mc, delta_searched=float(searched),
                           continued=continued, checked=bool(check))
