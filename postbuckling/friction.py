"""Friction in the 2-D solver: the sliding contact region and its detachment line.

Complete slip (docs/postbuckling.md section 9): where the sheet rests,
R(theta) < r < A, it slides inward against the Coulomb traction, a body
force f e_r per unit area (f = tau / A = mu h / l_g, ``Problem.friction``),
radial as in the axisymmetric state.  Its potential V = -f r (b = -grad V)
enters the plane-stress Airy form

    sigma_rr = Phi_r / r + Phi_tt / r^2 + V,   sigma_tt = Phi_rr + V,
    sigma_rt = -(Phi_t / r)_r,

so that div sigma + b = 0 for any Phi, and compatibility becomes

    grad^4 Phi = -(1 - nu) grad^2 V = (1 - nu) f / r     (flat patch).

In the lifted patch V = 0.  V jumps by [V] = V_in - V_out = f R across the
detachment line, so Phi is no longer C^3 there.  Continuity of the traction,
of the tangential strain and of the rotation (W and its first two
derivatives vanish on the line, so only the in-plane fields enter) give the
jumps [.] = (lifted) - (flat) of Phi's radial jets at fixed theta,

    [Phi]    = J0 = -f (g R - R^3 / 3)
    [Phi_r]  = J1 = -f g,          g'' + g = R^2 + (R^2)'' / 2
    [Phi_rr] = J2 :  [grad^2 Phi] = -2 f R
    [Phi_rrr]= J3 :  [d_n psi] = 0,   psi = grad^2 Phi + (1 - nu) V,

with the tangential derivatives of the jumps along the line turned into
jumps at fixed theta (:func:`jumps`).  For a circle R = X: J0 = -2 f X^3 / 3
(a gauge), J1 = -f X^2, J2 = -f X, J3 = -(1 - nu) f, which are the
axisymmetric conditions of :mod:`basestates` (sigma_rr and sigma_tt continuous,
u_r continuous).  At the free edge x = A: sigma_rr = sigma_rt = 0 with the
gauge Phi(A) = 0 give Phi_r(A) = f A^2.

The equation for g is solved harmonic by harmonic: its coefficient of
harmonic w is (1 - w^2 / 2) / (1 - w^2) times that of R^2.  Harmonic 1
resonates (a line that is not m-fold symmetric, as in Bloch block j = 1):
the friction then exerts a net force on the region inside the line,

    F = f int (R^2 / 2) e_r dtheta,

which the lifted patch carries to the indenter as a point force at the
centre (docs/postbuckling.md section 9, "Harmonic 1").  With (R^2)_1 the
harmonic-1 part of R^2 and k(theta) = f (R^2)_1 / 4, g is its periodic
part (the harmonic-1 coefficient, a relative gauge of Phi_in, set to 0)
plus the secular part -theta k' / f, and the lifted Airy function carries
the point force's Kelvin field

    Phi_K = x theta k'(theta) + (1 - nu) / 2 x log(x) k(theta),

sigma_rr = -(2 - b) k / x, sigma_tt = b k / x, sigma_rt = -b k' / x with
b = (1 - nu) / 2 (:func:`kelvin_stresses`): its
multivalued part x theta k' makes Phi_in's jets at the line those of
the secular g (so the jumps returned are the periodic parts, with the terms
that the secular part's derivatives leave behind), and its x log x part,
periodic, makes the displacement single-valued (no dislocation at the
centre); it belongs to the unknown Phi_in, so the indenter's rows apply to
Phi_in - (1 - nu) / 2 x log(x) k (:func:`kelvin_log_jets`).

Neglected: the change of the sliding direction under the wrinkles (the
friction stays radial) and any sticking inside a wrinkled state.
"""
from __future__ import annotations

import numpy as np

from .dual import Dual, Pair
from .mapped import along_s as _along   # a map (or Pair) along the line's first axis

__all__ = ["jumps", "resonant", "point_force", "kelvin_stresses", "kelvin_log_jets",
           "flat_source", "edge_slope"]


def _g_gain(w):
    """g'' + g = R^2 + (R^2)'' / 2 harmonic by harmonic: g_w = gain(w) (R^2)_w;
    0 at the resonant w = 1 (the periodic part's gauge; module docstring)."""
    w2 = np.asarray(w) ** 2
    resonance = w2 == 1
    return np.where(resonance, 0.0, (1 - w2 / 2) / np.where(resonance, 2.0, 1 - w2))


def _quarter_unit(w):
    """(R^2)_w / 4 on the harmonic w = 1, 0 elsewhere: k / f (module docstring)."""
    return np.where(np.asarray(w) == 1, 0.25, 0.0)


def resonant(wavenumbers) -> bool:
    """True where the line's equation for g has harmonic 1 to solve (the
    net friction force on a lifted region that is not m-fold symmetric);
    ``wavenumbers``: an array, or a Pair (the value's and the changes')."""
    if isinstance(wavenumbers, Pair):
        return resonant(wavenumbers.base) or resonant(wavenumbers.tangent)
    return bool(np.any(np.abs(np.asarray(wavenumbers)) == 1))


def point_force(basis, R, f: float):
    """k(theta) = f (R^2)_1 / 4 at the basis points: the angular profile of the
    point force's Kelvin field (module docstring); zero for an m-fold line.

    The force the indenter exerts on the sheet, F = f int (R^2 / 2) e_r
    dtheta, is -2 pi times the coefficient of sin(theta) (x) and of
    -cos(theta) (y) of k'."""
    R = R if isinstance(R, Dual) else np.asarray(R)
    return f * _along(basis.filtered(_quarter_unit), R * R)


def kelvin_stresses(k, dk, x, nu: float) -> tuple:
    """(sigma_rr, sigma_tt, sigma_rt) of the Kelvin field x theta k' + b x log(x) k,
    b = (1 - nu) / 2, with k'' = -k (harmonic 1): the point force at the centre,

        sigma_rr = -(2 - b) k / x,   sigma_tt = b k / x,   sigma_rt = -b k' / x,

    the plane-stress Kelvin solution (:func:`point_force` for the force).
    Its first part, x theta k', has sigma_rr = -2 k / x alone: the term that
    the bracket of the W equation gains (the rest is in Phi_in)."""
    b = (1 - nu) / 2
    return -(2 - b) * k / x, b * k / x, -b * dk / x


def kelvin_log_jets(k, x0: float, nu: float) -> list:
    """The jets (u, x0 u_x, x0^2 u_xx, x0^3 u_xxx) at x = x0 of the Kelvin
    field's periodic part u = (1 - nu) / 2 x log(x) k(theta)."""
    b = (1 - nu) / 2 * x0
    lg = np.log(x0)
    return [b * lg * k, b * (lg + 1) * k, b * k, -b * k]


def jumps(basis, R, f: float, nu: float) -> list:
    """[J0, J1, J2, J3]: the jumps (lifted - flat) of Phi, Phi_r, Phi_rr, Phi_rrr
    at fixed theta across the line r = R(theta) (module docstring).

    Parameters
    ----------
    basis : Sector or bloch.WaveBasis   the angular basis (``d_even``,
                        ``d_odd``, ``filtered``; no harmonic 1: :func:`resonant`)
    R : array or Dual   R(theta) at the basis points (real or complex; a Dual
                        in a Bloch block's assembly)
    f : float           the friction traction per unit area, tau / A
    nu : float          Poisson's ratio

    Notes
    -----
    With t the derivative along theta on the line (d/dtheta of a function
    of (R(theta), theta)), each jump of a theta-derivative follows from
    d/dtheta [u](R(theta), theta) = [u_t] + R' [u_r]:

        [Phi_t]   = K = -f R (g' - R R'),   [Phi_rt] = L = J1' - R' J2
        [Phi_tt]  = K' - R' L,               [Phi_rtt] = L' - R' (J2' - R' J3)

    and [grad^2 Phi] = J2 + J1 / R + [Phi_tt] / R^2 = -2 f R fixes J2;
    [d_n psi] = 0 with n ~ (1, -R' / R^2) in (d_r, d_t), [psi] = -(1 + nu) f R
    and [psi_r] = [d_r grad^2 Phi] + (1 - nu) f fixes J3.
    """
    R = R if isinstance(R, Dual) else np.asarray(R)
    d_even, d_odd = basis.d_even, basis.d_odd
    R1 = _along(d_even, R)
    RR = R * R
    g = _along(basis.filtered(_g_gain), RR)          # g's periodic part
    # the secular part of g, -theta k' / f: its derivatives leave -k' / f in
    # g', and, through the products below, -R k', -k' and -k in [Phi_tt],
    # [Phi_rt]_t and [Phi_rt]; its own (secular) terms are Phi_K's
    k = point_force(basis, R, f)
    dk = _along(d_even, k)
    J0 = -f * (g * R - R ** 3 / 3)
    J1 = -f * g
    K = -f * R * (_along(d_even, g) - R * R1) + R * dk
    stretch = 1 + (R1 / R) ** 2                      # |grad(r - R(theta))|^2
    J1t = _along(d_even, J1) + dk
    Ptt_part = _along(d_odd, K) - R * k - R1 * J1t   # [Phi_tt] without its R'^2 J2 term
    J2 = (-2 * f * R - J1 / R - Ptt_part / R ** 2) / stretch
    Ptt = Ptt_part + R1 ** 2 * J2                    # [Phi_tt]
    L = J1t - R1 * J2                                # [Phi_rt]
    J2t = _along(d_even, J2)
    P = -(1 + nu) * f * R                            # [psi] on the line
    Q = R1 * _along(d_even, P) / (R ** 2 + R1 ** 2) - (1 - nu) * f     # [d_r grad^2 Phi]
    # [d_r grad^2 Phi] = J3 + J2/R - J1/R^2 + [Phi_rtt]/R^2 - 2 [Phi_tt]/R^3
    J3 = (Q - J2 / R + J1 / R ** 2 - (_along(d_odd, L) - k - R1 * J2t) / R ** 2
          + 2 * Ptt / R ** 3) / stretch
    return [J0, J1, J2, J3]


def flat_source(x, f: float, nu: float):
    """The right side (1 - nu) f / x of grad^4 Phi on the flat patch."""
    return (1 - nu) * f / x


def edge_slope(A: float, f: float) -> float:
    """Phi_r at the free edge x = A (sigma_rr(A) = 0 with Phi(A) = 0): f A^2."""
    return f * A ** 2
