"""The lifted-disk base state: limits, convergence and failures."""
import math

import numpy as np
import pytest

from basestates import NewtonError, Problem, branch, solve, solve_fixed_radius
from basestates import lifted, paper


def test_small_lift_plate_limit():
    """Eqs. 15-17: X -> 2^(3/2) delta^(1/4), F -> 4 pi delta^(1/2) as delta, x0 -> 0.

    At delta = 1e-4 the nonlinearity is O(delta^2); the indenter correction
    vanishes as x0 -> 0 and is below 1e-3 relative by x0 = 6.25e-4 l_g."""
    d = 1e-4
    errs = []
    for x0 in (0.02, 0.005, 0.00125, 0.000625):
        s = solve(Problem(nu=0.5, x0=x0), d, N=128)
        assert s.converged
        errs.append((s.X / (paper.C_B * d ** 0.25) - 1, s.F / (paper.K_B * d ** 0.5) - 1))
    eX, eF = np.array(errs).T
    assert np.all(np.diff(eX) < 0) and np.all(np.diff(eF) < 0) and np.all(eX > 0)
    assert eX[-1] < 1e-3 and eF[-1] < 1e-3


def test_plate_profile_shape():
    """W = delta (1 - xi^4 + 4 xi^2 ln xi) (Eq. 15) in the plate limit."""
    d = 1e-4
    s = solve(Problem(nu=0.5, x0=0.000625), d, N=128)
    x = np.linspace(0.05, 0.95, 19) * s.X
    xi = x / s.X
    W = s.lifted(x)["W"]
    assert np.abs(W / d - (1 - xi ** 4 + 4 * xi ** 2 * np.log(xi))).max() < 5e-3


def test_spectral_convergence_in_N():
    """R, F and the stresses converge exponentially with N at fixed d/h = 16."""
    p = Problem(nu=0.47, x0=0.3)
    ref = solve(p, 16.0, N=160)
    errs = []
    ns = np.array([24, 32, 48, 64, 96])
    for n in ns:
        s = solve(p, 16.0, N=n, start=ref)
        srr = abs(s.sigma_rr_X - ref.sigma_rr_X) / ref.sigma_rr_X
        errs.append(max(abs(s.X - ref.X) / ref.X, abs(s.F - ref.F) / ref.F, srr))
    errs = np.array(errs)
    # geometric rate -d(log err)/dN: constant (exponential convergence), where an
    # algebraic N^-p decay would show a rate falling like p / N
    rate = -np.diff(np.log(errs[:4])) / np.diff(ns[:4])
    assert np.all(rate > 0.2) and rate[-1] > 0.8 * rate[0]
    assert errs[-1] < 1e-9


def test_large_lift_scaling_exponents():
    """R ~ (d/h)^(3/4), F ~ (d/h)^(3/2) for d >> h (Eqs. 1, 3), both outer conditions."""
    for outer in ("sliding", "clamped"):
        a, b = branch(Problem(nu=1 / 3, x0=0.05, outer=outer), [80.0, 160.0], N=160)
        kR = math.log(b.X / a.X) / math.log(2)
        kF = math.log(b.F / a.F) / math.log(2)
        assert abs(kR - 0.75) < 0.02 and abs(kF - 1.5) < 0.02


def test_sliding_and_clamped_prefactors_differ():
    """The clamped edge (the paper's Sec. IV) holds the disk out: a larger R and F
    than the sliding contact line at the same lift."""
    s = solve(Problem(nu=1 / 3, x0=0.05), 40.0)
    c = solve(Problem(nu=1 / 3, x0=0.05, outer="clamped"), 40.0)
    assert c.X > 1.05 * s.X and c.F > 1.1 * s.F


def test_schwerin_membrane():
    """No gravity, fixed radius, clamped edge, nu = 1/3: F a^2/(E h d^3) -> pi/3
    (S4-S6).  The indenter of radius b lowers the membrane lift by the factor
    1 - (b/a)^(2/3) of Schwerin's W = 1 - xi^(2/3), hence F by its cube."""
    p = Problem(nu=1 / 3, x0=1e-3, gravity=0.0, outer="clamped")
    vals = []
    for d in (30.0, 100.0, 300.0):
        s = solve_fixed_radius(p, d, 1.0, N=160)
        vals.append(s.F / (p.kappa * d ** 3) / (math.pi / 3) * (1 - p.x0 ** (2 / 3)) ** 3)
    assert vals[0] > vals[1] > vals[2]
    assert abs(vals[2] - 1) < 5e-3


def test_newton_failure_is_explained():
    p = Problem(nu=0.47, x0=0.3)
    far = solve(p, 1.0)
    with pytest.raises(NewtonError, match="continue in d"):
        solve(p, 200.0, N=48, start=far)


def test_too_few_points():
    with pytest.raises(ValueError, match="at least"):
        solve(Problem(), 1.0, N=8)


def test_whole_sheet_lifts_off():
    with pytest.raises(ValueError, match="whole sheet lifts off"):
        solve(Problem(nu=0.47, x0=0.3, A=6.0), 16.0)


def test_bad_lift():
    with pytest.raises(ValueError, match="delta"):
        solve(Problem(), -1.0)


def test_jacobian_is_exact():
    """The analytic/complex-step Jacobian matches central differences."""
    p = Problem(nu=0.4, x0=0.3, A=40.0, tau=0.5)
    n = 16
    s = solve(p, 3.0, N=n)
    u = s.vector + 1e-3 * np.sin(np.arange(2 * n + 2))
    J = lifted.jacobian(u, p, 3.0, n)
    h = 1e-6
    Jfd = np.column_stack([(lifted.residual(u + h * e, p, 3.0, n) - lifted.residual(u - h * e, p, 3.0, n)) / (2 * h)
                           for e in np.eye(2 * n + 2)])
    # column by column: a wrong small entry (a Robin coefficient ~0.2) must show
    assert np.all(np.abs(J - Jfd).max(axis=0) <= 1e-6 * np.maximum(np.abs(J).max(axis=0), 1.0))
