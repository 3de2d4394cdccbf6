"""Error indicators of a 2-D state: how well it is resolved, measured on the
state itself (docs/postbuckling.md section 5).

* The energy identity: at an equilibrium the indenter force is the slope of
  the energy along the branch, F~ = dE/d delta.  Between the equilibria
  q_-+ at delta -+ h (Newton from q -+ h t, t = dq/d delta the tangent, on
  the factors of the Jacobian at q)

      dE/d delta = [E(q_+, delta + h) - E(q_-, delta - h)] / (2 h),

  exact to O(h^2) (h = 1e-3 delta: 4e-8 relative, below every tolerance).
  The gap |F~ - dE/d delta| / F~ is zero for the exact solution and falls
  with resolution (F~ comes from the shear at the punch, E from integrals
  over the whole sheet: two independent functionals).  With friction the
  identity is F~ = dE/d delta + D, D the friction's dissipation rate
  (:func:`postbuckling.sliding.dissipation`, along the secant of q_-+).
* Coefficient tails: the Chebyshev (s) x cosine (m theta) coefficients of W
  and Phi on each patch; the radial tail is the largest of the last two
  Chebyshev rows relative to the largest coefficient, the angular tail the
  largest coefficient of the last harmonic relative to that of the first
  (cos(m theta)), 0 for an axisymmetric state.
* The decay of the same coefficients (:func:`spectra`, :func:`length_for`):
  the envelope of each spectrum (its largest entry from k on) falls
  geometrically for a smooth state, e_k ~ e_K rho^(k - K); the fit over its
  last third tells how many terms bring the last one to a tolerance, which
  is how far adaptive resolution grows a grid in one pass.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from basestates import chebyshev
from pathfollow import Factors, preconditioned_solve, tangent

from .fvk import Discretisation, jacobian
from .newton import (LiftOff, NewtonError, delta_column, in_annulus, jvp, krylov, solve,
                     unknown_sizes)
from .observables import energy
from .sliding import dissipation

__all__ = ["Indicators", "indicators", "tails_only", "EnergyBalance", "energy_balance",
           "Spectra", "spectra", "length_for"]


@dataclass(frozen=True)
class Indicators:
    """The error indicators of one state (all relative, >= 0).

    energy_gap : |F~ - dE/d delta| / F~; None where it is not defined, at a
        fold in delta (:func:`tails_only`)
    radial_tail : the largest radial tail of W, Phi (lifted patch), Phi (flat patch)
    angular_tail : the largest angular tail of the same fields
    """
    energy_gap: float | None
    radial_tail: float
    angular_tail: float

    def failed(self, settings) -> list:
        """The indicators above their tolerance in ``settings``, each with the
        remedy: [(name, value, tolerance, remedy)]."""
        out = []
        for name, tol, remedy in (
                ("energy_gap", settings.energy_tol, "raise --n-theta and --n-in"),
                ("radial_tail", settings.tail_tol, "raise --n-in (and --n-out)"),
                ("angular_tail", settings.tail_tol, "raise --n-theta")):
            value = getattr(self, name)
            if value is not None and not value <= tol:
                out.append((name, value, tol, remedy))
        return out

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class EnergyBalance:
    """The two slopes along one tangent of the branch at a state.

    slope : dE/d delta, the energy's derivative along the tangent
    dissipation : D, the friction's dissipation rate along it (0 frictionless)
    """
    slope: float
    dissipation: float

    def gap(self, F: float) -> float:
        """|F~ - dE/d delta - D| / F~, zero for the exact equilibrium."""
        return float(abs(F - self.slope - self.dissipation) / abs(F))


#: the half-width h / delta of the energy's central difference between the
#: equilibria at delta -+ h (measured at (80, 30, 16), d/h = 20: the
#: truncation 4e-8 at 1e-3 against 4e-6 at 1e-2; the states' rounding 4e-7
#: at 1e-4)
REL = 1e-3


def energy_balance(disc: Discretisation, q, delta: float, rel: float = REL,
                   J=None, near=None) -> EnergyBalance:
    """dE/d delta and D at a state, between the equilibria q_-+ at delta -+ h
    (h = rel delta), extrapolated from h and h / 3 (Richardson):

        S(h) = [E(q_+, delta + h) - E(q_-, delta - h)] / (2 h),
        D(h) = D(q; (q_+ - q_-) / (2 h)),
        dE/d delta = [9 S(h / 3) - S(h)] / 8,   D = [9 D(h / 3) - D(h)] / 8,

    exact to O(h^4): the central differences' h^2 terms cancel.  Where the
    branch bends strongly (near a bifurcation) that term is not small: on
    the 4-fold branch with friction 0.31 h past its period doubling, D(h)
    is 2e-4 of F~ off at h = 1e-3 delta (docs/postbuckling.md section 9).
    q_-+ are Newton's from q -+ h t (t = dq/d delta: G_q t
    = -G_delta) on the LU factors of G_q at (q, delta) itself, chord steps
    (a fresh Jacobian only if they do not contract), so that the value does
    not depend on the path that reached q.  The tangent alone is not used
    for the slope: it is the solve of an ill-conditioned system (collocated
    fourth derivatives) whose forward error reaches 2e-5 in the top modes
    where the states are good to 1e-10, and the slope along it carried that
    (3e-6 .. 8e-6 at one state solved from four starts; between converged
    states 5e-8).  Where q_-+ do not converge, or their guesses leave the
    annulus x0 < R < A (a fold in delta at hand, h too long), h is cut
    tenfold, then the slope is the tangent's,
    [E(q + h t, delta + h) - E(q - h t, delta - h)] / (2 h).  ``J``: the
    Jacobian at (q, delta) or its :class:`pathfollow.Factors`, when the
    caller has it already.  ``near``: on a grid of
    ``postbuckling.newton.KRYLOV_SIZE`` unknowns or more, the factors of a
    matrix near G_q (e.g. G_q - SHIFT M at q): the tangent is then GMRES on
    G_q itself preconditioned by them, and q_-+ Newton's on them (J is not
    factored unless GMRES fails, or the slope falls back on the tangent,
    which is then solved on J's own factors)."""
    def exact_tangent():
        own = jacobian(disc, q, delta) if J is None else J
        own = own if isinstance(own, Factors) else Factors.of(own)
        return own, tangent(own, delta_column(disc))

    t = None
    if near is not None and krylov(disc):
        factors = near
        t = preconditioned_solve(lambda v: jvp(disc, q, delta, v), near, -delta_column(disc),
                                 unknown_sizes(disc, q))
    approximate = t is not None             # GMRES's tangent: a guess for q_-+ only
    if t is None:
        factors, t = exact_tangent()

    def central(h):
        """(S(h), D(h)) between the equilibria at delta -+ h."""
        plus, minus = (solve(disc, q + sign * h * t, delta + sign * h, factors=factors).q
                       for sign in (1.0, -1.0))
        return np.array([(energy(disc, plus, delta + h) - energy(disc, minus, delta - h))
                         / (2 * h), dissipation(disc, q, (plus - minus) / (2 * h))])
    for h in (rel * delta, 0.1 * rel * delta):
        if not all(in_annulus(disc, q + sign * h * t) for sign in (1.0, -1.0)):
            continue                    # the tangent leaves the annulus within h (a fold)
        try:
            long = central(h)
            slope, D = (9 * central(h / 3) - long) / 8
        except (NewtonError, LiftOff):
            continue
        return EnergyBalance(float(slope), float(D))
    if approximate:                       # the slope is the tangent's: solve it exactly
        t = exact_tangent()[1]
    h = 0.1 * rel * delta                 # the tangent's difference, on the shorter step
    slope = (energy(disc, q + h * t, delta + h) - energy(disc, q - h * t, delta - h)) / (2 * h)
    return EnergyBalance(float(slope), float(dissipation(disc, q, t)))


def indicators(disc: Discretisation, q, delta: float, F: float, J=None,
               near=None) -> Indicators:
    """The :class:`Indicators` of the converged state q at ``delta`` (force F;
    ``J``: the Jacobian at (q, delta) if at hand, ``near``: factors near it,
    see :func:`energy_balance`)."""
    gap = energy_balance(disc, q, delta, J=J, near=near).gap(F)
    return Indicators(gap, *spectra(disc, q).tails())


def tails_only(disc: Discretisation, q) -> Indicators:
    """The :class:`Indicators` of a state at a fold in delta: the coefficient
    tails, and no energy identity.  There F~ - dE/d delta is the discrete
    state's non-stationarity along dq/d delta, which diverges at the fold
    like (delta_f - delta)^(-1/2) (docs/postbuckling.md section 9), so no
    resolution meets it; the tails do not depend on the path."""
    return Indicators(None, *spectra(disc, q).tails())


@dataclass(frozen=True)
class Spectra:
    """The coefficient magnitudes of a state, each relative to its reference.

    lifted : the largest |c| of each Chebyshev row of W and Phi on the lifted
        patch (over harmonics), relative to each field's largest (n_in rows)
    flat : the same of Phi on the flat patch (n_out rows)
    angular : the largest |c| of each harmonic k = 0 .. n_theta - 1 over rows
        and the three fields, relative to that of harmonic 1 (the reference
        of the angular tail; zeros for an axisymmetric state)
    """
    lifted: np.ndarray
    flat: np.ndarray
    angular: np.ndarray

    def tails(self) -> tuple:
        """(radial, angular): the larger of the last two Chebyshev rows of
        either patch, and the last harmonic (0 for an axisymmetric state)."""
        radial = max(float(self.lifted[-2:].max()), float(self.flat[-2:].max()))
        return radial, float(self.angular[-1]) if len(self.angular) > 1 else 0.0


def spectra(disc: Discretisation, q) -> Spectra:
    """The :class:`Spectra` of the state q (the coefficients :func:`indicators`'
    tails are read from)."""
    f = disc.unpack(q)
    rows, angular = [], np.zeros(disc.n_theta)
    for values in (f.W, f.phi_in, f.phi_out):
        c = np.abs(chebyshev.coefficients(values) @ disc.basis.to_coefficients.T)
        top = c.max()
        rows.append(c.max(axis=1) / top if top > 0 else np.zeros(c.shape[0]))
        if top > 0 and c.shape[1] > 1 and c[:, 1].max() > 1e-10 * top:
            k = c.max(axis=0)
            angular = np.maximum(angular, k / k[1])
    return Spectra(np.maximum(rows[0], rows[1]), rows[2], angular)


def length_for(spectrum, tol: float, start: int = 1) -> int | None:
    """The length n whose last entry the geometric decay of ``spectrum``
    puts at ``tol``: with e_k = max_{j >= k} |spectrum_j| (the envelope) and
    log e_k ~ a + b k fitted by least squares over the last third of
    k = start .. K (at least three entries),

        n = K + 1 + ceil((log tol - log e_K) / b),

    never below the present length.  None when the envelope does not decay
    (b >= 0) or is too short to fit: the decay says nothing."""
    e = np.maximum.accumulate(np.abs(np.asarray(spectrum, float))[::-1])[::-1]
    K = len(e) - 1
    k = np.arange(start, K + 1)
    k = k[len(k) - max(3, len(k) // 3):] if len(k) >= 3 else k
    if len(k) < 3 or e[K] <= 0:
        return None
    if e[K] <= tol:
        return len(e)
    b = np.polyfit(k, np.log(np.maximum(e[k], 1e-300)), 1)[0]
    if not b < 0:
        return None
    return int(K + 1 + np.ceil((np.log(tol) - np.log(e[K])) / b))
