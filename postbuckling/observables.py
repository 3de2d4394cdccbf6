"""What is measured on a 2-D state: force, detachment line, wrinkle amplitude,
energy, and the fields sampled anywhere (for maps and views).

Formulas (docs/postbuckling.md section 3):

- indenter force, from the shear on the indenter edge (W_x = W_t = 0 there,
  so the membrane terms vanish and the twist term integrates out) plus the
  weight of the punch disk:
  F~ = 2 pi x0 <W_xxx + W_xx / x0>_theta + pi x0^2;
- the wrinkle amplitude: the cos(m theta) coefficient of W and max - min of W
  on the circle r = c <R>, c = Settings.circle;
- the energy (units B h^2 / l_g^2), whose derivative dE/d delta is F~
  frictionless (with friction, F~ = dE/d delta + the friction's dissipation,
  :mod:`postbuckling.sliding`):
  bending (1/2)(grad^2 W)^2 - (1 - nu)/2 [W, W], stretching
  (sigma_rr^2 + sigma_tt^2 - 2 nu sigma_rr sigma_tt + 2 (1 + nu) sigma_rt^2)
  / (24 (1 - nu^2)) and gravity W, over the annulus, the flat patch and the
  punch disk (whose in-plane field is the regular Michell solution fitted
  to Phi's jets at x0).
"""
from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev as C

from basestates import chebyshev

from .fvk import Discretisation, punch_jets

__all__ = ["force", "sample", "amplitude", "energy", "stresses", "flat_stresses",
           "circle_values", "contact_line", "contact_extremes", "patch_integral"]


def force(disc: Discretisation, q) -> float:
    """The indenter force F~ = F / (rho g h l_g^2)."""
    f = disc.unpack(q)
    inner, _ = disc.patches(f.R)
    x0 = disc.problem.x0
    Wxx = inner.dx(inner.dx(f.W))
    Wxxx = inner.dx(Wxx)
    shear = disc.basis.mean(Wxxx[0] + Wxx[0] / x0)
    return float(2 * np.pi * x0 * shear + np.pi * x0 ** 2 * disc.problem.gravity)


def contact_line(disc: Discretisation, q, theta) -> np.ndarray:
    """The detachment line R(theta) / l_g at any angle (its cosine interpolant)."""
    R = disc.unpack(q).R
    return disc.basis.evaluate(disc.basis.to_coefficients @ R, np.atleast_1d(theta))


def contact_extremes(disc: Discretisation, q, n: int = 513) -> tuple:
    """(min, max) of R(theta) over the sector, on n angles of the interpolant
    (the collocation points never include the ends 0, pi/m, where a lobe's
    tip and trough lie)."""
    R = contact_line(disc, q, np.linspace(0, np.pi / disc.m, n))
    return float(R.min()), float(R.max())


def _coefficients(disc, values):
    """Chebyshev (s) x cosine (theta) coefficients of a field on a patch."""
    return chebyshev.coefficients(values) @ disc.basis.to_coefficients.T


def sample(disc: Discretisation, q, x, theta, field: str = "W") -> np.ndarray:
    """W (or 'phi') at arbitrary points (x, theta) (broadcast).

    W is zero on the flat patch and delta on the punch x < x0 (flat); theta
    may be any angle (the state is extended by its symmetry).  Phi is not
    defined here inside the punch: x < x0 is refused for 'phi'.
    """
    f = disc.unpack(q)
    x, theta = np.broadcast_arrays(np.asarray(x, float), np.asarray(theta, float))
    shape = x.shape
    x, theta = x.ravel(), theta.ravel()
    if field != "W" and np.any(x < disc.problem.x0):
        raise ValueError(f"sample: Phi is not represented inside the punch x < x0 = "
                         f"{disc.problem.x0:g}")
    R = contact_line(disc, q, theta)
    out = np.zeros(x.shape)
    k = np.arange(disc.n_theta) * disc.m
    cos = np.cos(np.outer(theta, k))
    pr = disc.problem
    patches = [(x <= R, f.W if field == "W" else f.phi_in, pr.x0, R)]
    if field != "W":
        patches.append((x > R, f.phi_out, R, pr.A))
    for where, values, a, b in patches:
        if not np.any(where):
            continue
        a = np.broadcast_to(a, x.shape)[where]
        b = np.broadcast_to(b, x.shape)[where]
        s = np.clip(2 * (x[where] - a) / (b - a) - 1, -1, 1)
        T = C.chebvander(s, values.shape[0] - 1)
        coef = _coefficients(disc, values)
        out[where] = np.einsum("pi,ik,pk->p", T, coef, cos[where])
    return out.reshape(shape)


def circle_values(disc: Discretisation, q, radius: float, n: int = 256):
    """theta (on the sector) and W on the circle r = radius."""
    theta = np.linspace(0, np.pi / disc.m, n)
    return theta, sample(disc, q, np.full(n, radius), theta)


def amplitude(disc: Discretisation, q, circle: float) -> tuple:
    """(|cos(m theta) coefficient|, max - min) of W on r = circle * <R>."""
    f = disc.unpack(q)
    radius = circle * float(disc.basis.mean(f.R))
    theta, w = circle_values(disc, q, radius)
    phi = disc.m * theta
    # cosine coefficient by the trapezoidal rule on [0, pi] (W is even, period 2 pi / m)
    c1 = np.trapezoid(w * np.cos(phi), phi) * 2 / np.pi
    return abs(float(c1)), float(w.max() - w.min())


def stresses(patch, phi, potential=0.0) -> dict:
    """sigma_rr, sigma_tt, sigma_rt from the Airy function on a patch, with the
    body-force potential V (``potential``, at the patch's nodes) on the normal
    stresses: sigma_rr = Phi_r / r + Phi_tt / r^2 + V, sigma_tt = Phi_rr + V."""
    d = patch.derivatives(phi)
    x = patch.x
    return {"rr": d["x"] / x + d["tt"] / x ** 2 + potential, "tt": d["xx"] + potential,
            "rt": -(d["xt"] / x - d["t"] / x ** 2)}


def flat_stresses(disc: Discretisation, q) -> dict:
    """The stresses on the flat patch of the state q, the friction's potential
    V = -f x included (docs/postbuckling.md section 9)."""
    f = disc.unpack(q)
    _, outer = disc.patches(f.R)
    return stresses(outer, f.phi_out, -disc.problem.friction * outer.x)


def _stretching(sig, nu, kappa):
    return (sig["rr"] ** 2 + sig["tt"] ** 2 - 2 * nu * sig["rr"] * sig["tt"]
            + 2 * (1 + nu) * sig["rt"] ** 2) / (2 * kappa)


def patch_integral(disc, patch, density) -> float:
    """The integral of ``density`` (at the patch's nodes) over the patch on
    the whole disk: 2 pi <int density x dx>_theta (complex for a complex step)."""
    w = chebyshev.quad_weights(patch.n)
    radial = (w[:, None] * density * patch.x).sum(axis=0) * patch.length / 2
    return 2 * np.pi * disc.basis.mean(radial)


def _punch_stretching(disc, phi_in, patch) -> float:
    """Stretching energy of the punch disk x < x0 (regular Michell solution)."""
    pr = disc.problem
    x0 = pr.x0
    jets = [phi_in]
    for _ in range(3):
        jets.append(patch.dx(jets[-1]))
    scaled = np.stack([x0 ** j * jets[j][0] for j in range(4)])        # (4, t)
    coef = scaled @ disc.basis.to_coefficients.T                         # (4, k)
    g, gw = np.polynomial.legendre.leggauss(24)
    x = x0 * (g + 1) / 2
    wx = gw * x0 / 2
    theta = disc.basis.points
    sig = {"rr": 0.0, "tt": 0.0, "rt": 0.0}
    for k, n in enumerate(disc.basis.wavenumbers):
        p = np.array([n, n + 2.0])
        ab = np.linalg.lstsq(punch_jets(n), coef[:, k], rcond=None)[0]
        for c, pp in zip(ab, p):
            r = c * (x[:, None] / x0) ** pp / x[:, None] ** 2
            cos, sin = np.cos(n * theta)[None, :], np.sin(n * theta)[None, :]
            sig["rr"] = sig["rr"] + r * (pp - n ** 2) * cos
            sig["tt"] = sig["tt"] + r * pp * (pp - 1) * cos
            sig["rt"] = sig["rt"] + r * n * (pp - 1) * sin
    dens = _stretching(sig, pr.nu, pr.kappa)
    return 2 * np.pi * float(disc.basis.mean((wx[:, None] * x[:, None] * dens).sum(axis=0)))


def energy(disc: Discretisation, q, delta: float) -> float:
    """Total potential energy in B h^2 / l_g^2 (d energy / d delta = F~)."""
    pr = disc.problem
    f = disc.unpack(q)
    inner, outer = disc.patches(f.R)
    dW = inner.derivatives(f.W)
    lap = dW["xx"] + dW["x"] / inner.x + dW["tt"] / inner.x ** 2
    bend = 0.5 * lap ** 2 - 0.5 * (1 - pr.nu) * inner.bracket(dW, dW, f.W)
    e = patch_integral(disc, inner, bend + pr.gravity * f.W
                        + _stretching(stresses(inner, f.phi_in), pr.nu, pr.kappa))
    e += patch_integral(disc, outer, _stretching(flat_stresses(disc, q), pr.nu, pr.kappa))
    e += _punch_stretching(disc, f.phi_in, inner) + pr.gravity * np.pi * pr.x0 ** 2 * delta
    return float(e)
