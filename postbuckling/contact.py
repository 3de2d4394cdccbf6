"""The unilateral contact conditions, checked on every converged state.

The discrete equations carry the contact by their topology: lifted on
x0 < x < R(theta), resting (W = 0) beyond.  A solution of them is a solution
of the complementarity problem

    W >= 0,  p >= 0,  p W = 0        (p: the plane's reaction)

only if (docs/postbuckling.md section 1)

- W >= 0 in the lifted patch (no touch-down inside it),
- the line reaction at R(theta) is compressive: -W_xxx(R^-) >= 0 (W rises
  as (R - x)^3 off the plane),
- the flat patch presses on the plane: p = 1 > 0 there (frictionless: W = 0
  and no load but the weight), always true, and
- x0 < R(theta) < A: the sheet's edge has not lifted off.

:func:`violations` measures the first two on a grid twice as fine as the
collocation grid; a state that fails them has changed topology (a
touch-down, a blister), which stage 1 does not follow.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fvk import Discretisation
from .observables import contact_line, sample

__all__ = ["Violations", "violations", "TOLERANCE"]

#: the relative undershoot accepted as rounding (of delta, of the reaction's size)
TOLERANCE = 1e-6


@dataclass(frozen=True)
class Violations:
    """min W / delta on the lifted patch, min reaction / max reaction at R
    (negative: violated), and whether x0 < R < A."""

    min_deflection: float
    min_reaction: float
    inside: bool

    @property
    def ok(self) -> bool:
        return (self.inside and self.min_deflection >= -TOLERANCE
                and self.min_reaction >= -TOLERANCE)

    def describe(self) -> str:
        if not self.inside:
            return "the detachment line left the annulus x0 < R < A (edge lift-off)"
        parts = []
        if self.min_deflection < -TOLERANCE:
            parts.append(f"W dips below the plane inside the lifted region (min W = "
                         f"{self.min_deflection:.2e} delta): a touch-down")
        if self.min_reaction < -TOLERANCE:
            parts.append("the line reaction at R(theta) turns tensile (min "
                         f"{self.min_reaction:.2e} of its largest value)")
        return "; ".join(parts) or "none"


def violations(disc: Discretisation, q, delta: float) -> Violations:
    """The contact conditions of the state q at the lift delta (module docstring)."""
    f = disc.unpack(q)
    pr = disc.problem
    inside = bool(np.all(f.R > pr.x0) and np.all(f.R < pr.A))
    if not inside:
        return Violations(-np.inf, -np.inf, False)
    inner, _ = disc.patches(f.R)
    reaction = -inner.dx(inner.dx(inner.dx(f.W)))[-1]
    top = max(float(np.abs(reaction).max()), 1e-300)
    n_s, n_t = 2 * disc.n_in, 4 * disc.n_theta
    theta = np.linspace(0, np.pi / disc.m, n_t)
    s = np.cos(np.pi * np.arange(1, n_s) / n_s)            # interior of the patch
    Rth = contact_line(disc, q, theta)
    x = pr.x0 + (Rth[None, :] - pr.x0) * (1 + s[:, None]) / 2
    w = sample(disc, q, x, np.broadcast_to(theta, x.shape))
    return Violations(float(w.min() / max(delta, 1e-300)), float(reaction.min() / top), True)
