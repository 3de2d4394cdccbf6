"""Stability inside the sector: folds and secondary bifurcations of the branch.

The Jacobian J = G_q at fixed lift holds every harmonic of the sector
(0, m, 2m, ..., (n_theta - 1) m), not only m.  Along the wrinkled branch it
is singular exactly where the branch has a fold in delta (a limit point) or
meets another branch (a secondary bifurcation, e.g. the 2m harmonic of a
5-fold state); between such points det J keeps its sign.  So

* the sign of det J is watched along the path, and a sign change is located
  on the step by Brent's method (a ``pathfollow.SignChange`` event) on the
  ratio g = det J / |det J_a| to the step's start a: near a simple zero it
  is linear in the eigenvalue that crosses (the others hardly change over a
  step), so Brent converges superlinearly (a normalised |det J|^(1/n) is a
  step function for n in the thousands, and Brent bisects);
* a fold and a branch point are told apart by the bordered Jacobian of the
  arclength step, K = [[J, G_delta], [t_q, t_delta]] with t the step's unit
  chord: K is regular at a fold (det K keeps its sign across it) and
  singular at a branch point (det K changes sign too);
* the harmonic of the event is the dominant cos(k m theta) of W in the null
  vector of J there (inverse iteration with J's LU factors);
* the parity of the unstable directions: a state whose det J has the sign of
  the stable branch just past a supercritical bifurcation has an even number
  of them (``stable`` True); each event flips it.  A parity, not a count:
  two eigenvalues crossing at once leave it unchanged.

The watches of a path (``pathfollow`` events): :class:`SectorWatch` on the
arclength path of the wrinkled branch, :class:`HarmonicWatch` on the
axisymmetric one (the harmonics 2m, 3m, ... of the sector).

docs/postbuckling.md section 6.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pathfollow import Factors, Found, SignChange, bracketed_root

from .axisymmetric import spread
from .bifurcation import harmonic_columns
from .fvk import Discretisation, harmonic_rows, jacobian
from .indicators import indicators
from .newton import delta_column, solve
from .observables import force

__all__ = ["Event", "log_det", "det_ratio", "inside_step", "null_wavenumber", "bordered_sign",
           "EVENT_KINDS", "SectorWatch", "HarmonicWatch"]

EVENT_KINDS = ("fold", "bifurcation")
#: an event is located to this fraction of its arclength step (about 1e-6 h)
XTOL = 1e-6
#: a zero of det J within this fraction of an end of its step is a sign flip
#: at a path point, not a crossing inside the step (Event.located)
AT_END = 1e-4


@dataclass(frozen=True)
class Event:
    """A singular point of the sector Jacobian on the branch.

    kind : 'fold' (the branch turns back in d) or 'bifurcation' (another
        branch crosses: a secondary bifurcation inside the sector)
    d_over_h, epsilon : where (the lift and the amplitude coordinate, in h)
    wavenumber : k m, the dominant angular wavenumber of the null vector's W
    resolved : the state there met the indicators' tolerances
        (postbuckling.indicators); if not, where the event lies is not converged
    located : the zero of det J lies inside its arclength step (False: at
        one of its ends, within AT_END: det J's sign flipped at a path point,
        which on a large grid is the rounding floor of its smallest singular
        values, not a crossing; recorded, never a result, never a stop)
    """

    kind: str
    d_over_h: float
    epsilon: float
    wavenumber: int
    resolved: bool
    located: bool = True

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"Event.kind = {self.kind!r}: one of {EVENT_KINDS}")

    def describe(self, m: int) -> str:
        what = ("a fold: the m-fold branch turns back in d, so under the imposed lift the "
                "sheet snaps beyond it" if self.kind == "fold" else
                "a secondary bifurcation inside the sector")
        where = ("" if self.resolved else "; at an unresolved state, so its lift is not "
                 "converged: raise --n-theta and --n-in")
        if not self.located:
            return (f"det J changed sign at the path point d/h = {self.d_over_h:.6g}, not "
                    "inside the step (its smallest singular values at the rounding floor of "
                    "the grid): not a located fold or bifurcation")
        return (f"{what} at d/h = {self.d_over_h:.6g} (amplitude coordinate "
                f"{self.epsilon:.4g} h; the null vector's W is dominated by the "
                f"{self.wavenumber}-fold harmonic, m = {m}{where})")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "d_over_h": self.d_over_h, "epsilon": self.epsilon,
                "wavenumber": self.wavenumber, "resolved": self.resolved,
                "located": self.located}


def log_det(J) -> tuple:
    """(sign, log |det J|) of the matrix J or of its :class:`pathfollow.Factors`
    (no second factorisation; slogdet: no overflow)."""
    if isinstance(J, Factors):
        sign, logdet = J.slogdet()
    else:
        sign, logdet = np.linalg.slogdet(J)
    return float(sign), float(logdet)


def det_ratio(J, log_ref: float, known: tuple | None = None) -> float:
    """g = sign(det J) exp(log |det J| - log_ref): det J relative to a
    reference |det| (the step's start), continuous and zero where J is
    singular.  ``known``: J's :func:`log_det` if at hand (J then unused)."""
    sign, logdet = log_det(J) if known is None else known
    return sign * float(np.exp(min(logdet - log_ref, 700.0))) if sign != 0 else 0.0


def inside_step(w: float) -> bool:
    """A zero at the fraction w of its step lies inside it (not within AT_END
    of an end, where det J's sign flipped at a path point)."""
    return bool(AT_END < w < 1 - AT_END)


def bordered_sign(J, dp, row_q, row_p: float) -> float:
    """The sign of det [[J, G_delta], [row_q, row_p]] (the arclength step's
    bordered Jacobian): it changes across a branch point, not across a fold."""
    K = np.block([[J, np.asarray(dp)[:, None]], [np.asarray(row_q)[None, :],
                                                 np.array([[row_p]])]])
    return float(np.linalg.slogdet(K)[0])


def null_wavenumber(disc: Discretisation, q, delta: float, sweeps: int = 3) -> int:
    """k m of the dominant cos(k m theta) of W in the null vector of J at
    (q, delta): inverse iteration from a vector with every harmonic."""
    factors = Factors.of(jacobian(disc, q, delta))
    rng = np.random.default_rng(0)
    v = rng.standard_normal(disc.size)
    for _ in range(sweeps):
        v = factors.solve(v)
        v /= np.abs(v).max()
    W = disc.unpack(v).W
    c = np.abs(W @ disc.basis.to_coefficients.T).max(axis=0)
    return int(disc.basis.wavenumbers[int(np.argmax(c))])


class SectorWatch:
    """The arclength event of det J's sign (postbuckling.sector): located on
    the step by Brent's method between corrected points on the chord's
    hyperplanes, told a fold (the path ends: a snap) or a secondary
    bifurcation (recorded, the path goes on) by the bordered Jacobian's sign,
    and its harmonic from the null vector.  Appends an Event to ``events``."""

    def __init__(self, disc, correct, projection, row, events, settings):
        self.disc, self.correct, self.projection, self.row = disc, correct, projection, row
        self.events, self.settings = events, settings
        self._seen = ()                     # ((point, log_det), ...) of the last step's ends

    def _J(self, point):
        J = getattr(point.result, "jacobian", None)     # Newton's last: at the iterate
        return J if J is not None else jacobian(self.disc, point.x, point.p)  # before x

    def _log_det(self, point) -> tuple:
        for seen, value in self._seen:      # b of a step is a of the next
            if seen is point:
                return value
        return log_det(self._J(point))

    def _ratio(self, point, ref: float) -> float:
        for seen, value in self._seen:      # the step's ends: no second Jacobian
            if seen is point:
                return det_ratio(None, ref, value)
        return det_ratio(self._J(point), ref)

    def _chord(self, a, b):
        ca, cb = (self.projection(p.x, p.p) for p in (a, b))
        t = (cb - ca) / np.linalg.norm(cb - ca)
        return ca, cb, t

    def _between(self, a, b, w):
        ca, cb, t = self._chord(a, b)
        return self.correct(a.x + w * (b.x - a.x), a.p + w * (b.p - a.p),
                            t @ self.projection.C, float(t @ self.projection.c),
                            float(t @ (ca + w * (cb - ca))))

    def __call__(self, a, b):
        la, lb = self._log_det(a), self._log_det(b)
        self._seen = ((a, la), (b, lb))
        (sa, ref), (sb, _) = la, lb
        if sa == 0 or sb == 0 or sa == sb:
            return None
        change = SignChange("det J", lambda p: self._ratio(p, ref), self._between, xtol=XTOL)
        hit = change(a, b)
        if hit is None:
            return None
        ca, cb, t = self._chord(a, b)
        row_q, row_p = t @ self.projection.C, float(t @ self.projection.c)
        g = delta_column(self.disc)
        same = (bordered_sign(self._J(a), g, row_q, row_p)
                == bordered_sign(self._J(b), g, row_q, row_p))
        x = hit.point
        w = float(t @ (self.projection(x.x, x.p) - ca) / np.linalg.norm(cb - ca))
        ind = indicators(self.disc, x.x, x.p, force(self.disc, x.x))
        event = Event("fold" if same else "bifurcation", float(x.p), float(self.row @ x.x),
                      null_wavenumber(self.disc, x.x, x.p), not ind.failed(self.settings),
                      inside_step(w))
        self.events.append(event)
        return Found(event.kind, x.p, x, event.describe(self.disc.m),
                     event.kind == "fold" and event.located, (a, b))


class HarmonicWatch:
    """On the axisymmetric path: the signs of det J_k (the sector Jacobian
    restricted to harmonic k m, k = 2 .. n_theta - 1); a change is located by
    Brent's method on det J_k along the path and recorded as an Event (never
    stops the path).  From the same Jacobian, one assembly per state,
    :meth:`sign_one` gives the sign of det J_1 (the m-fold bifurcation's test)."""

    def __init__(self, disc, events, settings):
        self.disc, self.events, self.settings = disc, events, settings
        self.one = disc.with_theta(1)
        self.ks = range(2, disc.n_theta)
        self.seen = {}

    def _tests(self, point) -> dict:
        if point.p not in self.seen:
            J = jacobian(self.disc, spread(self.disc, point.x), point.p)
            self.seen[point.p] = {k: log_det(self._block(J, k)) for k in (1, *self.ks)}
        return self.seen[point.p]

    def _block(self, J, k):
        return harmonic_rows(self.disc, J @ harmonic_columns(self.disc, k), k)

    def sign_one(self, point) -> float:
        """The sign of det J_1 at an axisymmetric point of the path."""
        return self._tests(point)[1][0]

    def __call__(self, a, b):
        if not self.ks:
            return None
        ta, tb = self._tests(a), self._tests(b)
        for k in self.ks:
            if ta[k][0] == tb[k][0]:
                continue

            def g(d, k=k, ref=ta[k][1]):
                st = solve(self.one, a.x + (d - a.p) / (b.p - a.p) * (b.x - a.x), d)
                J = jacobian(self.disc, spread(self.disc, st.q), d)
                return det_ratio(self._block(J, k), ref)
            d_k = bracketed_root(g, a.p, b.p, xtol=1e-6 * b.p).x
            st = solve(self.one, a.x + (d_k - a.p) / (b.p - a.p) * (b.x - a.x), d_k)
            ind = indicators(self.one, st.q, d_k, force(self.one, st.q))
            self.events.append(Event("bifurcation", float(d_k), 0.0, int(k * self.disc.m),
                                     not ind.failed(self.settings)))
        return None
