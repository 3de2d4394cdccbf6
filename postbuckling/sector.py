"""Stability inside the sector: folds and secondary bifurcations of the branch.

The Jacobian J = G_q at fixed lift holds every harmonic of the sector
(0, m, 2m, ..., (n_theta - 1) m), not only m.  Along the wrinkled branch it
is singular exactly where the branch has a fold in delta (a limit point) or
meets another branch (a secondary bifurcation, e.g. the 2m harmonic of a
5-fold state); between such points det J keeps its sign.  So

* the test function g = sign(det J) |det J|^(1/n) (continuous, zero where J
  is singular; n the number of unknowns) is watched along the path, and a
  sign change is located on the step by Brent's method (a
  ``pathfollow.SignChange`` event);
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

__all__ = ["Event", "det_test", "null_wavenumber", "bordered_sign", "EVENT_KINDS",
           "SectorWatch", "HarmonicWatch"]

EVENT_KINDS = ("fold", "bifurcation")


@dataclass(frozen=True)
class Event:
    """A singular point of the sector Jacobian on the branch.

    kind : 'fold' (the branch turns back in d) or 'bifurcation' (another
        branch crosses: a secondary bifurcation inside the sector)
    d_over_h, epsilon : where (the lift and the amplitude coordinate, in h)
    wavenumber : k m, the dominant angular wavenumber of the null vector's W
    resolved : the state there met the indicators' tolerances
        (postbuckling.indicators); if not, where the event lies is not converged
    """

    kind: str
    d_over_h: float
    epsilon: float
    wavenumber: int
    resolved: bool

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"Event.kind = {self.kind!r}: one of {EVENT_KINDS}")

    def describe(self, m: int) -> str:
        what = ("a fold: the m-fold branch turns back in d, so under the imposed lift the "
                "sheet snaps beyond it" if self.kind == "fold" else
                "a secondary bifurcation inside the sector")
        where = ("" if self.resolved else "; at an unresolved state, so its lift is not "
                 "converged: raise --n-theta and --n-in")
        return (f"{what} at d/h = {self.d_over_h:.6g} (amplitude coordinate "
                f"{self.epsilon:.4g} h; the null vector's W is dominated by the "
                f"{self.wavenumber}-fold harmonic, m = {m}{where})")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "d_over_h": self.d_over_h, "epsilon": self.epsilon,
                "wavenumber": self.wavenumber, "resolved": self.resolved}


def det_test(J) -> float:
    """g = sign(det J) |det J|^(1/n): continuous in the state, zero where J is
    singular (slogdet: no overflow).  ``J``: the matrix, or its
    :class:`pathfollow.Factors` (no second factorisation)."""
    if isinstance(J, Factors):
        sign, logdet = J.slogdet()
        n = len(J.r)
    else:
        sign, logdet = np.linalg.slogdet(J)
        n = J.shape[0]
    return float(sign * np.exp(logdet / n)) if sign != 0 else 0.0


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
        self.change = SignChange("det J", self._test, self._between, xtol=1e-8)

    def _J(self, point):
        J = getattr(point.result, "jacobian", None)     # Newton's last: at the iterate
        return J if J is not None else jacobian(self.disc, point.x, point.p)  # before x

    def _test(self, point):
        return det_test(self._J(point))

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
        hit = self.change(a, b)
        if hit is None:
            return None
        _, _, t = self._chord(a, b)
        row_q, row_p = t @ self.projection.C, float(t @ self.projection.c)
        g = delta_column(self.disc)
        same = (bordered_sign(self._J(a), g, row_q, row_p)
                == bordered_sign(self._J(b), g, row_q, row_p))
        x = hit.point
        ind = indicators(self.disc, x.x, x.p, force(self.disc, x.x))
        event = Event("fold" if same else "bifurcation", float(x.p), float(self.row @ x.x),
                      null_wavenumber(self.disc, x.x, x.p), not ind.failed(self.settings))
        self.events.append(event)
        return Found(event.kind, x.p, x, event.describe(self.disc.m), event.kind == "fold",
                     (a, b))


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
            tests = {k: det_test(harmonic_rows(self.disc, J @ harmonic_columns(self.disc, k),
                                               k)) for k in self.ks}
            J1 = harmonic_rows(self.disc, J @ harmonic_columns(self.disc, 1), 1)
            tests[1] = float(np.linalg.slogdet(J1)[0])
            self.seen[point.p] = tests
        return self.seen[point.p]

    def sign_one(self, point) -> float:
        """The sign of det J_1 at an axisymmetric point of the path."""
        return self._tests(point)[1]

    def __call__(self, a, b):
        if not self.ks:
            return None
        ta, tb = self._tests(a), self._tests(b)
        for k in self.ks:
            if (ta[k] > 0) == (tb[k] > 0):
                continue

            def g(d, k=k):
                st = solve(self.one, a.x + (d - a.p) / (b.p - a.p) * (b.x - a.x), d)
                J = jacobian(self.disc, spread(self.disc, st.q), d)
                return det_test(harmonic_rows(self.disc, J @ harmonic_columns(self.disc, k), k))
            d_k = bracketed_root(g, a.p, b.p, xtol=1e-6 * b.p).x
            st = solve(self.one, a.x + (d_k - a.p) / (b.p - a.p) * (b.x - a.x), d_k)
            ind = indicators(self.one, st.q, d_k, force(self.one, st.q))
            self.events.append(Event("bifurcation", float(d_k), 0.0, int(k * self.disc.m),
                                     not ind.failed(self.settings)))
        return None
