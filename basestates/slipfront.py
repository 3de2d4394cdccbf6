"""Partial slip: the sliding zone X < x < x* and the stuck zone beyond (docs/derivation.md section 3).

Under monotone loading from a flat, unstressed sheet the contact region
slides inward only near the detachment line.  In the sliding zone
X < x < x* the Coulomb traction mu rho g h opposes the inward slip, the
same body force tau / A per unit length (f = tau / A = mu h / l_g in these
units) as under complete slip, so (Eq. S34)

    sigma_rr = P - Q / x^2 - (2 + nu) f x / 3
    sigma_tt = P + Q / x^2 - (1 + 2 nu) f x / 3.

Beyond x* the sheet has never moved: u = 0, hence sigma = 0.  Traction and
displacement are continuous at the front, sigma_rr(x*) = 0 and u_r(x*) = 0,
i.e. sigma_tt(x*) = 0 too: one condition more than the constants P, Q, which
makes x* a free boundary,

    P = (1 + nu) f x* / 2,   Q = -(1 - nu) f x*^3 / 6.

With sigma_rr(X) = S the front xi = x* / X > 1 is the root of

    F(xi) = (1 - nu) xi^3 + 3 (1 + nu) xi - 2 (2 + nu) = 6 S / (f X),

(F(1) = 0, F' > 0: one root for S > 0) and the hoop stress at the
detachment line, which closes the lifted disk's Airy function, is

    sigma_tt(X) = f X [(1 + nu) xi / 2 - (1 - nu) xi^3 / 6 - (1 + 2 nu) / 3],
    d sigma_tt(X) / d S = [(1 + nu) - (1 - nu) xi^2] / [(1 - nu) xi^2 + (1 + nu)],

which runs from nu (xi = 1: no sliding zone, the clamped edge u_r = 0) to -1
(xi -> inf: the frictionless sheet, sigma_tt = -sigma_rr).  Once x* reaches A
the whole sheet slides and the complete-slip solution of
:mod:`basestates.contact` takes over; the two agree there (sigma_rr(A) = 0 in
both, and the solution with given S is unique), so the switch is continuous.
With f = 0 (tau = 0, or A = inf at fixed tau) x* is infinite: complete slip.

This is the loading branch only: unloading (reverse slip) is not modelled.
Every function accepts complex X and S (complex-step Jacobian of the lifted disk).
"""
from __future__ import annotations

import math

import numpy as np

from .sheet import Problem

__all__ = ["front_ratio", "front_hoop", "zone_coefficients"]


def _cubic(xi, nu):
    return (1.0 - nu) * xi ** 3 + 3.0 * (1.0 + nu) * xi - 2.0 * (2.0 + nu)


def front_ratio(problem: Problem, X, S):
    """xi = x* / X, the root of F(xi) = 6 S / (f X) (inf when f = 0).

    Newton's method from the large-xi asymptote (or 1), in complex arithmetic
    when X or S is complex; F is convex for xi > 0, so it converges
    monotonically from above.
    """
    f = problem.friction
    if f == 0.0:
        return math.inf
    nu = problem.nu
    s = 6.0 * S / (f * X)
    xi = 1.0 + 0.0 * s + np.maximum(np.real(s) / (1.0 - nu), 0.0) ** (1.0 / 3.0)
    for _ in range(100):
        step = (_cubic(xi, nu) - s) / (3.0 * (1.0 - nu) * xi ** 2 + 3.0 * (1.0 + nu))
        xi = xi - step
        if abs(step) <= 1e-15 * abs(xi):
            break
    return xi


def front_hoop(problem: Problem, X, S, xi):
    """sigma_tt(X) and d sigma_tt(X) / d S of the partial-slip solution with front xi."""
    nu, f = problem.nu, problem.friction
    stt = f * X * ((1.0 + nu) * xi / 2.0 - (1.0 - nu) * xi ** 3 / 6.0 - (1.0 + 2.0 * nu) / 3.0)
    d = ((1.0 + nu) - (1.0 - nu) * xi ** 2) / ((1.0 - nu) * xi ** 2 + (1.0 + nu))
    return stt, d


def zone_coefficients(problem: Problem, x_star):
    """(P, Q) of the sliding zone whose stresses vanish at the front x*."""
    nu, f = problem.nu, problem.friction
    return (1.0 + nu) * f * x_star / 2.0, -(1.0 - nu) * f * x_star ** 3 / 6.0
