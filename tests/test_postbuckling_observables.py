"""postbuckling.observables: the 2-D energy against a manufactured field.

The energy of a state is a sum of integrals (bending, stretching, gravity)
over the lifted patch, the flat patch and the punch disk.  Here every field
is a closed-form sum of x^p cos(n theta) terms on a wavy detachment line
R(theta), so its densities are known exactly.  The reference integrates them
with other quadratures (Gauss-Legendre in x on each ray, the periodic
trapezoidal rule over the whole circle) and analytic derivatives, with no
Chebyshev patch, chain rule or Michell fit of the code under test.  Every
theta-dependent term is present: sigma_rt, W_tt / x^2 in the Laplacian and
the twist part of [W, W], the punch's harmonics n > 0, and the friction's
potential on the flat patch.
"""
import numpy as np
import pytest

from basestates import Problem
from postbuckling.fvk import Discretisation, Fields
from postbuckling.observables import energy

PROBLEM = Problem(nu=0.47, x0=0.32, A=5.0, tau=1.0)
M = 3
DELTA = 1.7
P = np.polynomial.Polynomial


def _line(theta):
    return 2.5 + 0.15 * np.cos(M * theta) - 0.05 * np.cos(2 * M * theta)


#: each field as {n: polynomial in x} for sum_n P_n(x) cos(n theta)
GAP = P([-PROBLEM.x0, 1.0]) ** 4          # vanishes with three derivatives at x0
W = {0: DELTA + P([0, 0, -0.2, 0.03]), M: 0.3 * P([-PROBLEM.x0, 1.0]) ** 2 * P([1.0, 0.1]),
     2 * M: 0.05 * P([-PROBLEM.x0, 1.0]) ** 3}
#: inside the punch the regular Michell terms x^n, x^(n+2) of each harmonic;
#: PHI_IN adds terms that vanish with three derivatives at x0, so x0's jets
#: (all the code's punch field is fitted to) are the Michell part's
MICHELL = {0: P([0, 0, -3.0]), M: P([0, 0, 0, 0.8, 0, -0.5]), 2 * M: P([0] * 6 + [0.01, 0, -0.02])}
PHI_IN = {0: MICHELL[0] + GAP * P([0.4, -0.1]), M: MICHELL[M] + GAP * P([0.05]),
          2 * M: MICHELL[2 * M]}
PHI_OUT = {0: P([1.0, -2.0, 0.3]), M: P([0.2, 0.1, -0.05]), 2 * M: P([0, 0.03])}


def _derivatives(field, x, theta):
    """f, f_x, f_xx, f_t, f_xt, f_tt of sum_n P_n(x) cos(n theta)."""
    out = dict.fromkeys(("f", "x", "xx", "t", "xt", "tt"), 0.0)
    for n, p in field.items():
        c, s = np.cos(n * theta), np.sin(n * theta)
        v, v1, v2 = p(x), p.deriv(1)(x), p.deriv(2)(x)
        out["f"] = out["f"] + v * c
        out["x"] = out["x"] + v1 * c
        out["xx"] = out["xx"] + v2 * c
        out["t"] = out["t"] - n * v * s
        out["xt"] = out["xt"] - n * v1 * s
        out["tt"] = out["tt"] - n * n * v * c
    return out


def _stretching(d, x, potential=0.0):
    nu, kappa = PROBLEM.nu, PROBLEM.kappa
    rr = d["x"] / x + d["tt"] / x ** 2 + potential
    tt = d["xx"] + potential
    rt = -(d["xt"] / x - d["t"] / x ** 2)
    return (rr ** 2 + tt ** 2 - 2 * nu * rr * tt + 2 * (1 + nu) * rt ** 2) / (2 * kappa)


def _bending(d, x):
    lap = d["xx"] + d["x"] / x + d["tt"] / x ** 2
    det = d["xx"] * (d["x"] / x + d["tt"] / x ** 2) - (d["xt"] / x - d["t"] / x ** 2) ** 2
    return 0.5 * lap ** 2 - (1 - PROBLEM.nu) * det


def _over(a, b, density, theta, n=60):
    """int_0^{2 pi} int_a^b density(x, theta) x dx dtheta, a, b per angle."""
    g, w = np.polynomial.legendre.leggauss(n)
    a, b = np.broadcast_to(a, theta.shape), np.broadcast_to(b, theta.shape)
    x = a[None, :] + (b - a)[None, :] * (g[:, None] + 1) / 2
    t = np.broadcast_to(theta, x.shape)
    radial = (w[:, None] * density(x, t) * x).sum(axis=0) * (b - a) / 2
    return 2 * np.pi * radial.mean()


def _reference_energy():
    theta = np.linspace(0, 2 * np.pi, 512, endpoint=False)
    x0, A, g = PROBLEM.x0, PROBLEM.A, PROBLEM.gravity
    R = _line(theta)

    def lifted(x, t):
        dw = _derivatives(W, x, t)
        return _bending(dw, x) + g * dw["f"] + _stretching(_derivatives(PHI_IN, x, t), x)

    def flat(x, t):
        return _stretching(_derivatives(PHI_OUT, x, t), x, -PROBLEM.friction * x)

    def punch(x, t):
        return _stretching(_derivatives(MICHELL, x, t), x)

    return (_over(x0, R, lifted, theta) + _over(R, A, flat, theta)
            + _over(1e-12, x0, punch, theta) + g * np.pi * x0 ** 2 * DELTA)


def _state(disc):
    R = _line(disc.basis.points)
    inner, outer = disc.patches(R)
    t = disc.basis.points[None, :]
    return disc.pack(Fields(_derivatives(W, inner.x, t)["f"],
                            _derivatives(PHI_IN, inner.x, t)["f"],
                            _derivatives(PHI_OUT, outer.x, t)["f"], R))


@pytest.fixture(scope="module")
def reference():
    return _reference_energy()


def test_energy_equals_the_integral_of_its_densities(reference):
    """The discrete energy converges to the manufactured field's energy, and
    every term counts: each theta-dependent one is far above the gap."""
    errors = []
    for n_in, n_theta in ((24, 8), (40, 14), (48, 20)):
        disc = Discretisation(PROBLEM, M, n_in, 24, n_theta)
        errors.append(abs(energy(disc, _state(disc), DELTA) / reference - 1))
    assert errors[-1] < 1e-10
    assert errors[0] > errors[-1]
