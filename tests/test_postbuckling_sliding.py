"""postbuckling/sliding.py: the flat patch's displacement against exact plane
elasticity (Michell's solutions and the friction's particular solution), and
the energy identity with friction, F~ = dE/d delta + D."""
import numpy as np
import pytest

from postbuckling.validate import INDICATOR_FLOOR

from basestates import Problem
from postbuckling import sliding
from postbuckling.axisymmetric import axisymmetric_branch
from postbuckling.fvk import Discretisation, Fields
from postbuckling.indicators import energy_balance
from postbuckling.observables import force

PR = Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0, slip="complete")
M = 5


def _michell(p, n, nu):
    """u_r / (x^(p-1) cos(n theta)) of Phi = x^p cos(n theta), plane stress, E = 1
    (the U_p of stability.operator._phi_stuck_rows)."""
    return ((p - n * n) - nu * p * (p - 1)) / (p - 1)


@pytest.mark.parametrize("wavy", [0.0, 0.6])
def test_radial_displacement_is_that_of_exact_plane_elasticity(wavy):
    disc = Discretisation(PR, M, 8, 32, 8)
    th = disc.basis.points
    R = 9.0 + wavy * np.cos(M * th)
    _, outer = disc.patches(R)
    x, t = outer.x, np.broadcast_to(th, outer.x.shape)
    f, nu, k = PR.friction, PR.nu, PR.kappa
    terms = [(2.0, 0, 0.3), (M, M, 2e-5), (M + 2, M, -3e-8), (-M, M, 4e3), (2 - M, M, 0.7),
             (2 * M, 2 * M, 1e-14)]
    phi = (1 - nu) * f * x ** 3 / 9           # sigma = the toolkit's sliding annulus
    exact = -f * (1 - nu ** 2) * x ** 2 / (3 * k)
    for p, n, c in terms:
        phi = phi + c * x ** p * np.cos(n * t)
        exact = exact + c * _michell(p, n, nu) * x ** (p - 1) * np.cos(n * t) / k
    q = disc.pack(Fields(np.zeros((8, 8)), np.zeros((8, 8)), phi, R))
    u = sliding.radial_displacement(disc, q)
    # the floor (measured): the resolution of x^-5 on the wavy patch (4e-7 at
    # n_out = 28) and the rounding of Phi's third derivatives (psi_r at the
    # edge: 1e-8 at n_out = 24, growing like n_out^6); a wrong term is O(1)
    np.testing.assert_allclose(u, exact, atol=1e-6 * np.abs(exact).max())


def test_the_energy_identity_holds_with_friction_and_fails_without_the_dissipation():
    disc = Discretisation(PR, M, 64, 24, 1)
    s = axisymmetric_branch(disc, [8.0])[0]
    F = force(disc, s.q)
    b = energy_balance(disc, s.q, s.delta)
    dE, D = b.slope, b.dissipation
    assert b.gap(F) == pytest.approx(abs(F - dE - D) / F, rel=1e-12)
    # measured 5e-7 (n_in = 64) on 2026-12-20's machine and 3.2e-6 on this
    # kind's of 2026-12-21, the same code: the identity's reproducibility
    # floor between machines and paths (postbuckling.validate.INDICATOR_FLOOR);
    # without the dissipation the gap is D / F > 0.1
    assert abs(F - dE - D) / F < INDICATOR_FLOOR
    assert D > 0.1 * F                                # the friction dissipates: it matters


def test_no_dissipation_without_friction():
    disc = Discretisation(PR.with_(tau=0.0), M, 32, 16, 1)
    s = axisymmetric_branch(disc, [4.0])[0]
    assert sliding.dissipation(disc, s.q, np.ones_like(s.q)) == 0.0
