"""Error indicators of a 2-D state: how well it is resolved, measured on the
state itself (docs/postbuckling.md section 5).

* The energy identity: at an equilibrium the indenter force is the slope of
  the energy along the branch, F~ = dE/d delta.  Along the tangent t = dq/d
  delta (G_q t = -G_delta, one solve with the converged Jacobian)

      dE/d delta = [E(q + h t, delta + h) - E(q - h t, delta - h)] / (2 h),

  exact to O(h^2) (h = 1e-4 delta: 1e-9 relative, below every tolerance).
  The gap |F~ - dE/d delta| / F~ is zero for the exact solution and falls
  with resolution (F~ comes from the shear at the punch, E from integrals
  over the whole sheet: two independent functionals).  With friction the
  identity is F~ = dE/d delta + D, D the friction's dissipation rate
  (:func:`postbuckling.sliding.dissipation`, along the same tangent).
* Coefficient tails: the Chebyshev (s) x cosine (m theta) coefficients of W
  and Phi on each patch; the radial tail is the largest of the last two
  Chebyshev rows relative to the largest coefficient, the angular tail the
  largest coefficient of the last harmonic relative to that of the first
  (cos(m theta)), 0 for an axisymmetric state.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from basestates import chebyshev
from pathfollow import tangent

from .fvk import Discretisation, jacobian
from .newton import delta_column
from .observables import energy
from .sliding import dissipation

__all__ = ["Indicators", "indicators", "EnergyBalance", "energy_balance"]


@dataclass(frozen=True)
class Indicators:
    """The error indicators of one state (all relative, >= 0).

    energy_gap : |F~ - dE/d delta| / F~
    radial_tail : the largest radial tail of W, Phi (lifted patch), Phi (flat patch)
    angular_tail : the largest angular tail of the same fields
    """
    energy_gap: float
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
            if not value <= tol:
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


def energy_balance(disc: Discretisation, q, delta: float, rel: float = 1e-4,
                   J=None) -> EnergyBalance:
    """dE/d delta and D along the branch's tangent (module docstring), the
    tangent solved with the Jacobian at (q, delta) itself: a Jacobian from
    elsewhere (Newton's last, at the iterate before q) would make the value
    depend on the path that reached q.  ``J``: that Jacobian (or its
    :class:`pathfollow.Factors`), when the caller has it already."""
    J = jacobian(disc, q, delta) if J is None else J
    t = tangent(J, delta_column(disc))
    h = rel * delta
    slope = (energy(disc, q + h * t, delta + h) - energy(disc, q - h * t, delta - h)) / (2 * h)
    return EnergyBalance(float(slope), float(dissipation(disc, q, t)))


def _tails(disc, values) -> tuple:
    """(radial, angular) tails of a field's coefficients on a patch."""
    c = np.abs(chebyshev.coefficients(values) @ disc.basis.to_coefficients.T)
    top = c.max()
    if top == 0:
        return 0.0, 0.0
    radial = float(c[-2:].max() / top)
    if c.shape[1] < 2:
        return radial, 0.0
    first = c[:, 1].max()
    angular = float(c[:, -1].max() / first) if first > 1e-10 * top else 0.0
    return radial, angular


def indicators(disc: Discretisation, q, delta: float, F: float, J=None) -> Indicators:
    """The :class:`Indicators` of the converged state q at ``delta`` (force F;
    ``J``: the Jacobian at (q, delta) if at hand, see :func:`energy_balance`)."""
    f = disc.unpack(q)
    tails = [_tails(disc, v) for v in (f.W, f.phi_in, f.phi_out)]
    gap = energy_balance(disc, q, delta, J=J).gap(F)
    return Indicators(gap, max(t[0] for t in tails), max(t[1] for t in tails))
