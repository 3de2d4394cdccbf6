"""The planar frictional contact-region solution (S40-S46)."""
import math

import numpy as np
import pytest

from basestates import Problem, contact


@pytest.mark.parametrize("A", [20.0, 60.0])
def test_closed_form_solves_lame_with_friction(A):
    p = Problem(nu=0.4, A=A, tau=0.8, slip="complete")
    X, S = 8.0, 1.3
    x = np.linspace(X, A, 2001)
    srr, stt = contact.stresses(p, X, S, x)
    # sigma_rr' + (sigma_rr - sigma_tt)/x + tau/A = 0   (Eq. 25 in these units)
    d = np.gradient(srr, x, edge_order=2)
    assert np.abs(d + (srr - stt) / x + p.tau / A).max() < 1e-5
    assert abs(srr[0] - S) < 1e-12 and abs(srr[-1]) < 1e-12
    # compatibility: hoop strain e_tt = u/r with u from the radial strain
    u = x * (stt - p.nu * srr)
    err = np.gradient(u, x, edge_order=2) - (srr - p.nu * stt)
    assert np.abs(err).max() < 1e-4


def test_robin_is_the_outer_hoop_stress():
    p = Problem(nu=0.47, A=30.0, tau=1.1)
    X, S = 10.0, 2.0
    alpha, beta = contact.robin(p, X)
    _, stt = contact.stresses(p, X, S, [X])
    assert math.isclose(alpha * S * X + beta, stt[0], rel_tol=1e-13)


def test_infinite_frictionless_limit():
    p = Problem(nu=0.3)
    alpha, beta = contact.robin(p, 5.0)
    assert alpha == -1.0 / 5.0 and beta == 0.0          # (x Psi)' = 0: sigma_tt = -sigma_rr


def test_clamped_option():
    p = Problem(nu=0.3, outer="clamped")
    alpha, beta = contact.robin(p, 4.0)
    assert alpha == 0.3 / 4.0 and beta == 0.0


def test_detachment_beyond_edge():
    with pytest.raises(ValueError, match="whole sheet lifts off"):
        contact.robin(Problem(A=10.0), 10.5)
