"""The sliding contact region: its in-plane displacement and the friction's work.

With friction the indenter's work is not the change of the energy alone:
the friction f e_r (per unit area, f = tau / A) acts on the resting sheet as
it slides, so along the loading branch (docs/postbuckling.md section 9)

    F~ = dE/d delta + D,    D = -f int_Omega du_r/d delta dA >= 0,

Omega = {R(theta) < r < A} the contact region and du_r/d delta the rate at
fixed r (u_r < 0: the sheet slides inward, the friction dissipates).  D
needs the radial displacement of the flat patch, which follows from its
stresses (plane stress with the toolkit's stiffness kappa = 12 (1 - nu^2):
kappa eps = (1 + nu) sigma - nu tr(sigma) I):

- on the edge circle r = A the hoop strain eps_tt = (u_r + d_t u_t) / A and
  the shear d_t u_r - u_t = A (eps_rt - omega) give

      u_r'' + u_r = A [eps_tt + d_t eps_rt - d_t omega],

  with d_t omega = (A / kappa) psi_r, psi = grad^2 Phi + (1 - nu) V (kappa
  grad omega is the rotated gradient of psi), solved harmonic by harmonic
  (no harmonic 1: the rigid translation, absent with m-fold symmetry; the
  rigid rotation does not enter);
- inward at fixed theta, u_r(r) = u_r(A) - int_r^A eps_rr dr.

By Reynolds' theorem for the moving inner boundary,

    int_Omega du_r/d delta dA = d/d delta int_Omega u_r dA
                                + int_0^{2 pi} u_r(R) R dR/d delta dtheta.
"""
from __future__ import annotations

import numpy as np

from basestates import chebyshev

from .fvk import Discretisation
from .observables import flat_stresses, patch_integral

__all__ = ["radial_displacement", "dissipation"]

_STEP = 1e-30          # the complex step along the tangent


def radial_displacement(disc: Discretisation, q) -> np.ndarray:
    """u_r on the flat patch's nodes (n_out, n_theta), in the units where the
    strain is du/dx (module docstring)."""
    pr = disc.problem
    f = disc.unpack(q)
    _, outer = disc.patches(f.R)
    sig = flat_stresses(disc, q)
    k, nu, A = pr.kappa, pr.nu, pr.A
    e_rr = (sig["rr"] - nu * sig["tt"]) / k
    e_tt = (sig["tt"] - nu * sig["rr"]) / k
    psi_r = outer.dx(outer.laplacian(f.phi_out)) - (1 - nu) * pr.friction
    basis = disc.basis
    psi_r = psi_r[-1]
    # on the edge x = A the patch's angular derivative is at fixed x (its beta = 0)
    e_rt_t = basis.d_odd @ ((1 + nu) * sig["rt"][-1] / k)
    source = A * (e_tt[-1] + e_rt_t - A * psi_r / k)
    w = basis.wavenumbers.astype(float)
    u_edge = basis.evaluate((basis.to_coefficients @ source) / (1 - w ** 2), basis.points)
    Q = chebyshev.antiderivative(disc.n_out)
    inward = (Q[-1] - Q) @ e_rr                              # int_s^1 e_rr ds'
    return u_edge[None, :] - (outer.length / 2)[None, :] * inward


def dissipation(disc: Discretisation, q, t) -> float:
    """D = -f int_Omega du_r/d delta dA along the branch's tangent t = dq/d delta
    (d/d delta int_Omega u_r dA by complex step: no cancellation; 0 frictionless)."""
    fr = disc.problem.friction
    if not fr:
        return 0.0
    qc = q + 1j * _STEP * t
    u = radial_displacement(disc, qc)          # its real part is u_r at q itself
    _, outer = disc.patches(disc.unpack(qc).R)
    slope = float(np.imag(patch_integral(disc, outer, u)) / _STEP)
    R, R_dot = disc.unpack(q).R, disc.unpack(t).R
    flux = 2 * np.pi * float(disc.basis.mean(u[0].real * R * R_dot))
    return -fr * (slope + flux)
