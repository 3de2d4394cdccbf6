"""Stability inside the sector: folds and secondary bifurcations of the branch.

The Jacobian J = G_q at fixed lift holds every harmonic of the sector
(0, m, 2m, ..., (n_theta - 1) m), not only m.  Along the wrinkled branch it
is singular exactly where the branch has a fold in delta (a limit point) or
meets another branch (a secondary bifurcation, e.g. the 2m harmonic of a
5-fold state).  The test is the sector's stability pencil
(:mod:`postbuckling.pencil`),

    J y = lambda M y,   M = the collocated Eulerian W on the W-equation rows,

whose eigenvalues nearest zero (shift-invert with the shift -0.05) are
those of modes with a W; the lowest real part found is the state's verdict
(stable inside the sector when > 0).  The
sign of det J, the test this replaces, is unreliable on large grids: J's
smallest singular values, set by Airy-dominated directions that carry no
mass, are at the rounding floor of its norm there, and the sign flipped
between neighbouring states (docs/postbuckling.md section 6).  So

* a change between the two ends of an arclength step in the number of
  negative eigenvalues (counted in the window both ends' values cover) is
  an eigenvalue crossing zero, on an unstable branch too; it is located by
  Brent's method (a ``pathfollow.SignChange`` event) on the eigenvalue
  nearest zero, between corrected points on the chord's hyperplanes;
* a fold and a branch point are told apart by the lift's direction along
  the path: the delta-component of the tangent of the arclength step's
  bordered system K = [[J, G_delta], [t_q, t_delta]] (t the step's unit
  chord) changes sign across a fold, where the branch turns back in delta,
  and keeps it across a branch point;
* the harmonic of the event is the dominant cos(k m theta) of W in the
  critical eigenvector (the one nearest zero).

The watches of a path (``pathfollow`` events): :class:`SectorWatch` on the
arclength path of the wrinkled branch, :class:`HarmonicWatch` on the
axisymmetric one (the harmonics 2m, 3m, ... of the sector, each its own
small block, whose determinant is well conditioned).

docs/postbuckling.md section 6.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pathfollow import Factors, Found, SignChange, bracketed_root

from .axisymmetric import spread
from .bifurcation import harmonic_columns
from .fvk import Discretisation, harmonic_rows, jacobian
from .indicators import indicators, tails_only
from .newton import delta_column, solve
from .observables import force
from .pencil import SHIFT, mass, nearest, shifted_factors

__all__ = ["Event", "SectorSpectrum", "sector_spectrum", "Analyses", "log_det", "det_ratio",
           "lift_direction", "EVENT_KINDS", "SectorWatch", "HarmonicWatch"]

EVENT_KINDS = ("fold", "bifurcation")
#: an event is located to this fraction of its arclength step (about 1e-6 h)
XTOL = 1e-6
#: the sector pencil's eigenvalues found at each state (those nearest the shift)
EIGENVALUES = 6


@dataclass(frozen=True)
class Event:
    """A singular point of the sector Jacobian on the branch.

    kind : 'fold' (the branch turns back in d) or 'bifurcation' (another
        branch crosses: a secondary bifurcation inside the sector)
    d_over_h, epsilon : where (the lift and the amplitude coordinate, in h)
    wavenumber : k m, the dominant angular wavenumber of the critical mode's W
    resolved : the state there met the indicators' tolerances
        (postbuckling.indicators); if not, where the event lies is not converged.
        At a fold, its coefficient tails (the energy identity is not defined
        there: :func:`postbuckling.indicators.tails_only`)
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
                f"{self.epsilon:.4g} h; the critical mode's W is dominated by the "
                f"{self.wavenumber}-fold harmonic, m = {m}{where})")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "d_over_h": self.d_over_h, "epsilon": self.epsilon,
                "wavenumber": self.wavenumber, "resolved": self.resolved}


@dataclass(frozen=True, eq=False)
class SectorSpectrum:
    """The sector pencil at one state (module docstring).

    values : the real parts of the EIGENVALUES eigenvalues nearest the shift,
        sorted;  harmonics : k m, the dominant cos(k m theta) of each mode's W
    modes : (size, EIGENVALUES) the eigenvectors (real, max |W| = 1), in the
        unknowns of the state's Discretisation
    radius : the largest |lambda - SHIFT| found: the window the values cover
    """

    values: tuple
    harmonics: tuple
    modes: np.ndarray = field(repr=False)
    radius: float = 0.0

    @property
    def lowest(self) -> float:
        """The smallest real part found."""
        return self.values[0]

    @property
    def harmonic(self) -> int:
        """The harmonic of the lowest mode."""
        return self.harmonics[0]

    @property
    def stable(self) -> bool:
        """No eigenvalue found has a negative real part."""
        return self.lowest > 0.0

    @property
    def critical(self) -> int:
        """The index of the eigenvalue nearest zero (the one that crosses)."""
        return int(np.argmin(np.abs(self.values)))

    def negatives(self, radius: float) -> int:
        """How many eigenvalues with |lambda - SHIFT| <= radius have a
        negative real part."""
        return sum(1 for v in self.values if v < 0 and abs(v - SHIFT) <= radius)


def sector_spectrum(disc: Discretisation, q, delta: float, J=None,
                    factors=None, M=None) -> SectorSpectrum:
    """The :class:`SectorSpectrum` of the state q at ``delta``: the
    EIGENVALUES eigenvalues of J y = lambda M y nearest the shift
    :data:`postbuckling.pencil.SHIFT` (-0.05, just below zero), by
    shift-invert (:func:`postbuckling.pencil.nearest`).  ``J``: the Jacobian
    at (q, delta) when at hand; ``factors``: those of J - SHIFT M at
    (q, delta) when at hand (then J is not used); ``M``: the pencil's mass
    at q when at hand."""
    if J is None and factors is None:
        J = jacobian(disc, q, delta)
    M = mass(disc, disc.basis, disc.unpack(q)) if M is None else M
    values, vectors = nearest(J, M, EIGENVALUES, SHIFT, factors)
    order = np.argsort(values.real)
    modes, harmonics = [], []
    for i in order:
        y = vectors[:, i]
        y = (y / y[np.argmax(np.abs(y))]).real          # the phase that makes it real
        W = disc.unpack(y).W
        c = np.abs(W @ disc.basis.to_coefficients.T).max(axis=0)
        harmonics.append(int(disc.basis.wavenumbers[int(np.argmax(c))]))
        modes.append(y / np.abs(W).max())
    return SectorSpectrum(tuple(float(v) for v in values.real[order]), tuple(harmonics),
                          np.array(modes).T, float(np.abs(values - SHIFT).max()))


class Analyses:
    """The Jacobian at a state of a path and its :class:`SectorSpectrum`,
    each computed once per state: the sector watch needs them at the ends of
    every arclength step, and the reported step (landed on the end of one)
    needs the same two.  Calling it with a ``pathfollow.Point`` returns
    (J, spectrum) at (point.x, point.p), from the last ``keep`` states
    (matched by value; two: the ends of a step, each a dense n x n matrix)
    or fresh."""

    def __init__(self, disc: Discretisation, keep: int = 2):
        self.disc, self.keep = disc, keep
        self._done = []                     # [(key, (J, spectrum)), ...], newest last
        self._factors = None

    def _kept(self, point):
        key = (float(point.p), np.asarray(point.x).tobytes())
        return key, next((value for k, value in self._done if k == key), None)

    def __call__(self, point) -> tuple:
        key, value = self._kept(point)
        if value is not None:
            return value
        J = jacobian(self.disc, point.x, point.p)
        M = mass(self.disc, self.disc.basis, self.disc.unpack(point.x))
        factors = shifted_factors(J, M, SHIFT)
        value = (J, sector_spectrum(self.disc, point.x, point.p, factors=factors, M=M))
        self._done = (self._done + [(key, value)])[-self.keep:]
        self._factors = factors
        return value

    def factors(self):
        """The LU factors of J - SHIFT M at the newest state analysed (None
        before the first): on a grid of ``postbuckling.newton.KRYLOV_SIZE``
        unknowns or more they precondition the next correction's GMRES,
        so that a continuation step assembles no Jacobian of its own while
        they serve."""
        return self._factors

    def jacobian(self, point) -> np.ndarray:
        """J at the point: the kept one, else assembled (no spectrum)."""
        value = self._kept(point)[1]
        return value[0] if value is not None else jacobian(self.disc, point.x, point.p)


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


def lift_direction(J, dp, row_q, row_p: float) -> float:
    """The delta-component of the tangent z of the bordered system
    [[J, G_delta], [row_q, row_p]] z = (0, 1): oriented by the row (the
    arclength step's chord), it changes sign across a fold in delta and keeps
    it across a branch point."""
    K = np.block([[J, np.asarray(dp)[:, None]], [np.asarray(row_q)[None, :],
                                                 np.array([[row_p]])]])
    e = np.zeros(K.shape[0])
    e[-1] = 1.0
    return float(Factors.of(K).solve(e)[-1])


class SectorWatch:
    """The arclength event of the sector pencil (postbuckling.sector): an
    eigenvalue crossing zero (the count of negative ones changes), located on
    the step by Brent's method on the eigenvalue nearest zero between
    corrected points on the chord's hyperplanes, told a fold
    (the path ends: a snap) or a secondary bifurcation (recorded, the path
    goes on) by the lift's direction along the path, its harmonic from the
    critical mode.  Appends an Event to ``events``."""

    def __init__(self, disc, correct, projection, row, events, settings, analyses=None):
        self.disc, self.correct, self.projection, self.row = disc, correct, projection, row
        self.events, self.settings = events, settings
        self.analyses = Analyses(disc) if analyses is None else analyses

    def _J(self, point):
        return self.analyses.jacobian(point)

    def _spectrum(self, point) -> SectorSpectrum:
        return self.analyses(point)[1]

    def _chord(self, a, b):
        ca, cb = (self.projection(p.x, p.p) for p in (a, b))
        t = (cb - ca) / np.linalg.norm(cb - ca)
        return ca, cb, t

    def _between(self, a, b, w):
        ca, cb, t = self._chord(a, b)
        return self.correct(a.x + w * (b.x - a.x), a.p + w * (b.p - a.p),
                            *self.projection.rows(t), float(t @ (ca + w * (cb - ca))))

    def __call__(self, a, b):
        sa, sb = self._spectrum(a), self._spectrum(b)
        window = min(sa.radius, sb.radius)      # eigenvalues found at both ends
        if sa.negatives(window) == sb.negatives(window):
            return None

        def nearest_zero(p):
            s = self._spectrum(p)
            return s.values[s.critical]
        change = SignChange("the sector eigenvalue nearest zero", nearest_zero, self._between,
                            xtol=XTOL)
        hit = change(a, b)
        if hit is None:
            return None
        _, _, t = self._chord(a, b)
        row_q, row_p = self.projection.rows(t)
        g = delta_column(self.disc)
        fold = (np.sign(lift_direction(self._J(a), g, row_q, row_p))
                != np.sign(lift_direction(self._J(b), g, row_q, row_p)))
        x = hit.point
        s = self._spectrum(x)
        ind = (tails_only(self.disc, x.x) if fold else
               indicators(self.disc, x.x, x.p, force(self.disc, x.x)))
        event = Event("fold" if fold else "bifurcation", float(x.p), float(self.row @ x.x),
                      s.harmonics[s.critical], not ind.failed(self.settings))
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
