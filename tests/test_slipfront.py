"""Partial slip: the stuck zone beyond r*, the onset of complete slip d*, and
thresholds on a partially sliding sheet (basestates.slipfront, docs/derivation.md
sections 3 and 4)."""
import json
import math

import numpy as np
import pytest
import scipy.linalg as sla

import basestates as bs
from basestates import Problem, contact, slipfront
from stability import assemble, eigen, find_threshold, smallest
from stability import operator as op

# a large sheet with friction: d* ~ 32 h beyond d_w ~ 21 h (partial slip at threshold)
LARGE = Problem(nu=0.47, x0=0.3, A=100.0, tau=1.0)


def test_closed_form_solves_S34_with_a_stuck_front():
    p = Problem(nu=0.4, x0=0.3, A=60.0, tau=2.0)
    X, S = 8.0, 0.9
    x_star = contact.slip_front(p, X, S)
    assert X < x_star < p.A
    x = np.linspace(X, x_star, 4001)
    srr, stt = contact.stresses(p, X, S, x)
    f = p.tau / p.A
    d = np.gradient(srr, x, edge_order=2)
    assert np.abs(d + (srr - stt) / x + f).max() < 1e-5      # Eq. S34 in the sliding zone
    assert abs(srr[0] - S) < 1e-12
    P, Q = slipfront.zone_coefficients(p, x_star)                        # the front: unstressed
    assert abs(P - Q / x_star ** 2 - (2 + p.nu) * f * x_star / 3) < 1e-12
    assert abs(P + Q / x_star ** 2 - (1 + 2 * p.nu) * f * x_star / 3) < 1e-12
    beyond = np.linspace(x_star * 1.0001, p.A, 50)
    assert np.all(np.array(contact.stresses(p, X, S, beyond)) == 0.0)   # stuck, unstressed
    u = contact.radial_displacement(p, x[:-1], srr[:-1], stt[:-1])
    assert np.all(u < 0)                   # the sliding zone slides inward (friction outward)
    # compatibility: the radial strain is du/dx
    u_full = contact.radial_displacement(p, x, srr, stt)
    err = np.gradient(u_full, x, edge_order=2) - (srr - p.nu * stt) / p.kappa
    assert np.abs(err).max() < 1e-6 * np.abs(srr).max()


def test_outer_hoop_and_its_derivative():
    p = Problem(nu=0.47, A=80.0, tau=1.5)
    X = 6.0
    for Psi in (0.5 * X, 2.0 * X, 20.0 * X):
        stt, d, x_star = contact.outer_hoop(p, X, Psi)
        _, stt_true = contact.stresses(p, X, Psi / X, [X])
        assert abs(stt - stt_true[0]) < 1e-12 * max(1, abs(stt))
        h = 1e-6 * Psi
        fd = (contact.outer_hoop(p, X, Psi + h)[0] - contact.outer_hoop(p, X, Psi - h)[0]) / (2 * h)
        assert abs(d - fd) < 1e-7
        cs = contact.outer_hoop(p, X + 1e-30j, Psi)[0].imag / 1e-30       # analytic in X
        fdx = (contact.outer_hoop(p, X + 1e-6, Psi)[0]
               - contact.outer_hoop(p, X - 1e-6, Psi)[0]) / 2e-6
        assert abs(cs - fdx) < 1e-6 * max(1, abs(cs))
    # the slope of sigma_tt(X) in sigma_rr(X) runs from nu (no sliding zone) to -1
    _, d_small = slipfront.front_hoop(p, X, 1e-9, slipfront.front_ratio(p, X, 1e-9))
    assert abs(d_small - p.nu) < 1e-6
    _, d_big = slipfront.front_hoop(p, X, 1e9, slipfront.front_ratio(p, X, 1e9))
    assert abs(d_big + 1) < 1e-3


def test_slip_onset_refuses_unresolved_states():
    with pytest.raises(ValueError, match="not resolved with N = 96"):
        bs.slip_onset(Problem(A=1000.0, tau=0.05))
    assert bs.slip_onset(Problem(A=1000.0, tau=0.05), N=256) > 70


def test_complete_slip_sets_in_continuously_at_d_star():
    p = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.943)
    d_star = bs.slip_onset(p)
    below = bs.solve(p, d_star * (1 - 1e-6))
    assert not below.complete_slip and below.slip_front < p.A
    assert abs(below.slip_front / p.A - 1) < 1e-5
    at = bs.solve(p, d_star)
    full = bs.solve(p.with_(slip="complete"), d_star)
    for a, b in ((at.X, full.X), (at.F, full.F), (at.sigma_rr_X, full.sigma_rr_X)):
        assert abs(a / b - 1) < 1e-8
    ta, tf = at.lifted([at.X])["sigma_tt"][0], full.lifted([full.X])["sigma_tt"][0]
    assert abs(ta / tf - 1) < 1e-8
    assert bs.solve(p, 1.01 * d_star).complete_slip


def test_without_friction_per_area_partial_is_complete():
    """tau = 0 (finite A) and A = inf (fixed tau): the front is at infinity, and
    the state is today's complete-slip one, to the last bit."""
    for p in (Problem(A=40.0, tau=0.0), Problem(tau=1.0)):
        a, b = bs.solve(p, 12.0), bs.solve(p.with_(slip="complete"), 12.0)
        assert a.complete_slip and math.isinf(a.slip_front)
        assert a.X == b.X and a.F == b.F and np.array_equal(a.Psi, b.Psi)
        assert bs.slip_onset(p) == 0.0
    # d* is a property of the sheet: the same whichever branch the problem asks for
    assert bs.slip_onset(LARGE.with_(slip="complete")) == bs.slip_onset(LARGE) > 0


def test_partial_slip_stiffens_the_contact_region():
    """At the same d (before d*) the stuck zone holds the sheet: smaller R and F
    than complete slip, and a stronger hoop compression at R (the friction of
    the stuck zone no longer pushes the hoop stress up)."""
    a = bs.solve(LARGE, 15.0)
    b = bs.solve(LARGE.with_(slip="complete"), 15.0)
    assert not a.complete_slip and a.X < b.X and a.F < b.F
    sa, sb = a.lifted([a.X])["sigma_tt"][0], b.lifted([b.X])["sigma_tt"][0]
    assert sa < sb < 0


def test_partial_base_state_converges_spectrally():
    ref = bs.solve(LARGE, 18.0, N=160)
    assert not ref.complete_slip
    ns = np.array([24, 32, 48, 64])
    errs = np.array([abs(bs.solve(LARGE, 18.0, N=n, start=ref).X / ref.X - 1) for n in ns])
    rate = -np.diff(np.log(errs)) / np.diff(ns)
    assert np.all(rate > 0.2) and errs[-1] < 1e-8


@pytest.mark.parametrize("m", [2, 3, 7])
def test_displacement_of_the_airy_powers(m):
    """U_p, V_p of _phi_stuck_rows satisfy all three plane-stress strain
    relations for each biharmonic power x^p cos(m theta)."""
    nu, h = 0.37, 1e-6
    for p in (m, -m, m + 2, 2 - m):
        cu = ((p - m * m) - nu * p * (p - 1)) / (p - 1)
        cv = (p * (p - 1) - nu * (p - m * m) - cu) / m
        U, V = (lambda r: cu * r ** (p - 1)), (lambda r: cv * r ** (p - 1))
        r = 1.7
        srr, stt = (p - m * m) * r ** (p - 2), p * (p - 1) * r ** (p - 2)
        assert abs((U(r + h) - U(r - h)) / (2 * h) - (srr - nu * stt)) < 1e-6
        assert abs((U(r) + m * V(r)) / r - (stt - nu * srr)) < 1e-13 * max(1.0, abs(stt - nu * srr))
        shear = -m * U(r) / r + (V(r + h) - V(r - h)) / (2 * h) - V(r) / r
        g_over_r = lambda s: s ** (p - 1)                          # noqa: E731
        assert abs(shear - 2 * (1 + nu) * m * (g_over_r(r + h) - g_over_r(r - h)) / (2 * h)) \
            < 1e-6


def _explicit_annulus_lambda(base, m, N):
    """lambda_min with phi in the sliding annulus as 4 explicit coefficients:
    matching at X (C^3 up to the moving line's friction jumps,
    op.line_jumps, dR = f''(X) / reaction) and u_r = u_theta = 0 at x* as 6
    rows of an unreduced pencil (a second discretisation of the stuck-front
    condition)."""
    grid = op.discretise(base.x_in, base.x_out, m, N)
    b = op.blocks(grid, base, "coupled", base.A)
    D, c, X, xs, nu = grid.D, grid.c, base.x_out, base.slip_front, base.nu
    powers = [m, -m, m + 2, 2 - m]
    G = np.column_stack([op._power_derivs(p, X) * (X / xs) ** p for p in powers])
    U = [((p - m * m) - nu * p * (p - 1)) / (p - 1) for p in powers]
    V = [(p * (p - 1) - nu * (p - m * m) - u) / m for p, u in zip(powers, U)]
    inner = op._phi_inner_rows(m, base.x_in) @ op._end_rows(D, c, 0)
    dR = c ** 2 * D[2][-1] / base.line_reaction
    moving = -np.outer(op.line_jumps(m, X, base.friction, nu), dR)
    Z4, ZN = np.zeros((4, N)), np.zeros((N - 4, 4))
    K = np.block([[b.lhs_f, -b.brW, ZN],
                  [b.Cf, np.zeros((4, N)), np.zeros((4, 4))],
                  [b.kappa * b.brW, b.bend, ZN],
                  [np.zeros((2, N)), inner, np.zeros((2, 4))],
                  [moving, op._end_rows(D, c, -1), -G],
                  [np.zeros((2, 2 * N)), np.array([U, V])]])
    M = np.zeros_like(K)
    M[:N - 4, :N] = b.rhs_f
    vals = sla.eig(K, M, right=False)
    vals = vals[np.isfinite(vals)]
    return vals


#: strong friction: the stuck front close to the line (x* / X = 1.67 at d/h = 20)
NEAR_FRONT = Problem(nu=0.47, x0=0.3, A=100.0, tau=30.0)


@pytest.mark.parametrize("problem, modes", [(LARGE, (2, 6, 8)), (NEAR_FRONT, (2, 3, 5))])
def test_stuck_front_condition_by_a_second_discretisation(problem, modes):
    """The front enters with the weight (X / x*)^(2m - 2): e^-20 for m = 6, 8
    on LARGE (x* / X = 5.1), O(1) for m = 2, 3 near the front, where every
    term of the stuck rows moves lambda."""
    base = bs.solve(problem, 20.0)
    assert not base.complete_slip
    for m in modes:
        lam = smallest(base, m).value
        vals = _explicit_annulus_lambda(base, m, 48)
        nearest = vals[np.argmin(np.abs(vals - lam))]
        # the two assemblies agree to the pencil's rounding floor: < 1e-8 on
        # 2026-12-20's machine, 1.5e-8 (NEAR_FRONT, m = 2) on 2026-12-21's of
        # the same kind, the same code
        assert abs(nearest.real - lam) < 3e-8 * max(1, abs(lam)) and abs(nearest.imag) < 1e-6
        assert vals.real.min() >= lam - 3e-8 * max(1, abs(lam))     # nothing below it


def test_partial_eigenvalue_converges_and_backends_agree():
    base = bs.solve(LARGE, 20.0)
    ref = smallest(base, 8, N=64).value
    errs = [abs(smallest(base, 8, N=n).value - ref) for n in (16, 20, 24)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-6 * max(1, abs(ref))
    P = assemble(base, 8, N=48)
    d = eigen.solve(P.lhs, P.rhs, "dense").values.real.min()
    s = eigen.solve(P.lhs, P.rhs, "sparse", k=6).values.real.min()
    assert abs(s - d) < 1e-8 * max(1, abs(d))


def test_partial_slip_pencil_on_slepc(slepc):
    base = bs.solve(LARGE, 20.0)
    P = assemble(base, 8, N=48)
    d = eigen.solve(P.lhs, P.rhs, "dense").values.real.min()
    s = eigen.solve(P.lhs, P.rhs, "slepc", k=6).values.real.min()
    assert abs(s - d) < 1e-8 * max(1, abs(d))


def test_threshold_on_a_partially_sliding_sheet():
    """Where d* > d_w the stuck zone moves the threshold (earlier, another m);
    modes that go unstable only past d* are the same on both branches."""
    part = find_threshold(LARGE, modes=range(5, 11), check=False, table=True)
    full = find_threshold(LARGE.with_(slip="complete"), modes=range(5, 11), check=False,
                          table=True)
    d_star = bs.slip_onset(LARGE)
    assert part.d_w_over_h < d_star and not part.base_state.complete_slip
    assert part.d_w_over_h < full.d_w_over_h
    per = {t.m: (t.d_w_over_h, u.d_w_over_h) for t, u in zip(part.modes, full.modes)}
    late = [m for m, (a, b) in per.items() if b > 1.05 * d_star]
    assert late and all(abs(per[m][0] / per[m][1] - 1) < 1e-8 for m in late)
    d = part.to_dict()
    assert d["slip"] == "partial" and d["complete_slip"] is False
    assert d["slip_front_over_lg"] == pytest.approx(part.base_state.slip_front)


def test_cli_reports_the_slip(capsys):
    from basestates.cli import main as bs_main
    from stability.cli import main as st_main
    assert bs_main(["--d-over-h", "15", "--a-over-lg", "100", "--tau", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete_slip"] is False and 15 < out["slip_front_over_lg"] < 100
    assert bs_main(["--d-over-h", "15", "--a-over-lg", "100", "--tau", "1", "--json",
                    "--slip", "complete"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete_slip"] is True and out["slip_front_over_lg"] is None
    assert st_main(["threshold", "--a-over-lg", "100", "--tau", "1", "--modes", "7:9",
                    "--no-check", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["d_star_over_h"] == pytest.approx(bs.slip_onset(LARGE), rel=1e-9)
    assert out["complete_slip"] is False and out["slip"] == "partial"


def test_newton_and_sweep_agree_on_a_partially_sliding_sheet():
    """The Newton threshold differentiates through the moving front (the stepped
    state carries a complex x*): it converges to the sweep's threshold."""
    newton = find_threshold(LARGE, modes=range(5, 12), method="newton")
    sweep = find_threshold(LARGE, modes=range(5, 12), method="sweep")
    assert not newton.base_state.complete_slip
    assert newton.m == sweep.m == 8 and newton.converged and sweep.converged
    assert abs(newton.d_w_over_h / sweep.d_w_over_h - 1) < 1e-6
