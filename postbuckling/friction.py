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
cos(k m theta) is (1 - (k m)^2 / 2) / (1 - (k m)^2) times that of R^2, which
needs no harmonic k m = 1 (the net friction force on a lifted region that is
not m-fold symmetric, m >= 2; a Bloch block j = 1 would resonate).

Neglected: the change of the sliding direction under the wrinkles (the
friction stays radial) and any sticking inside a wrinkled state.
"""
from __future__ import annotations

import numpy as np

from .dual import Dual
from .mapped import along_s as _along   # a map (or Pair) along the line's first axis

__all__ = ["jumps", "resonant", "flat_source", "edge_slope"]


def _g_gain(w):
    """g'' + g = R^2 + (R^2)'' / 2 harmonic by harmonic: g_k = gain(k) (R^2)_k."""
    return (1 - w ** 2 / 2) / (1 - w ** 2)


def resonant(wavenumbers) -> bool:
    """True where the line's equation for g has harmonic 1 to solve (the
    net friction force on a lifted region that is not m-fold symmetric)."""
    return bool(np.any(np.abs(np.asarray(wavenumbers)) == 1))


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
    g = _along(basis.filtered(_g_gain), R * R)
    J0 = -f * (g * R - R ** 3 / 3)
    J1 = -f * g
    K = -f * R * (_along(d_even, g) - R * R1)
    stretch = 1 + (R1 / R) ** 2                      # |grad(r - R(theta))|^2
    J1t = _along(d_even, J1)
    Ptt_part = _along(d_odd, K) - R1 * J1t           # [Phi_tt] without its R'^2 J2 term
    J2 = (-2 * f * R - J1 / R - Ptt_part / R ** 2) / stretch
    Ptt = Ptt_part + R1 ** 2 * J2                    # [Phi_tt]
    L = J1t - R1 * J2                                # [Phi_rt]
    J2t = _along(d_even, J2)
    P = -(1 + nu) * f * R                            # [psi] on the line
    Q = R1 * _along(d_even, P) / (R ** 2 + R1 ** 2) - (1 - nu) * f     # [d_r grad^2 Phi]
    # [d_r grad^2 Phi] = J3 + J2/R - J1/R^2 + [Phi_rtt]/R^2 - 2 [Phi_tt]/R^3
    J3 = (Q - J2 / R + J1 / R ** 2 - (_along(d_odd, L) - R1 * J2t) / R ** 2
          + 2 * Ptt / R ** 3) / stretch
    return [J0, J1, J2, J3]


def flat_source(x, f: float, nu: float):
    """The right side (1 - nu) f / x of grad^4 Phi on the flat patch."""
    return (1 - nu) * f / x


def edge_slope(A: float, f: float) -> float:
    """Phi_r at the free edge x = A (sigma_rr(A) = 0 with Phi(A) = 0): f A^2."""
    return f * A ** 2
