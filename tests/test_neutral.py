"""Newton on the neutral curve: real m, exact derivatives, m_c, integer m*, edges."""
import math

import numpy as np
import pytest

from basestates import Problem, Sheet, branch, solve
from stability import assemble, find_threshold, smallest
from stability import sensitivity as S
from stability.spectrum import smallest_of

P0 = Problem(nu=0.47, x0=0.3)


@pytest.fixture(scope="module")
def state():
    return branch(Problem(nu=0.47, x0=0.3, A=20.0), [13.0])[0]


def test_integer_m_is_bit_identical_and_real_m_is_continuous(state):
    a, b = assemble(state, 7), assemble(state, 7.0)
    assert np.array_equal(a.lhs, b.lhs) and np.array_equal(a.rhs, b.rhs) and b.m == 7
    lam = smallest(state, 7).value
    assert abs(smallest(state, 7 + 1e-7).value - lam) < 1e-6 * abs(lam)
    assert smallest(state, 7.5).value != lam


def test_disk_needs_an_integer_m():
    from stability import Profile
    with pytest.raises(ValueError, match="integer"):
        assemble(Profile(np.linspace(0.0, 1.0, 3), -1.0, -1.0), 2.5, model="paper")


@pytest.mark.parametrize("model", ["coupled", "paper"])
def test_complex_step_pencil_derivatives_match_finite_differences(state, model):
    """d lhs / d m and d lhs / d delta (along the base-state tangent) by complex
    step against central differences of the assembled matrices."""
    m, h = 6.3, 1e-3
    dl, dr = S.pencil_derivative(state, m, model, 32, dm=1.0)
    fd = (assemble(state, m + h, model=model, N=32).lhs
          - assemble(state, m - h, model=model, N=32).lhs) / (2 * h)
    assert np.abs(fd - dl).max() < 1e-6 * np.abs(dl).max()
    assert np.abs(dr).max() == 0.0                       # rhs does not depend on m
    dU = S.tangent(state)
    dl, dr = S.pencil_derivative(state, m, model, 32, dU=dU)
    p = state.problem
    hi = solve(p, state.delta + h, start=state)
    lo = solve(p, state.delta - h, start=state)
    for k, d in (("lhs", dl), ("rhs", dr)):
        fd = (getattr(assemble(hi, m, model=model, N=32), k)
              - getattr(assemble(lo, m, model=model, N=32), k)) / (2 * h)
        assert np.abs(fd - d).max() < 1e-5 * np.abs(d).max()


@pytest.mark.parametrize("model", ["coupled", "paper"])
def test_eigenvalue_derivatives_match_finite_differences(state, model):
    m, h = 6.3, 1e-3
    P = assemble(state, m, model=model)
    pair, y = smallest_of(P)
    w = S.left_vector(P.lhs, P.rhs, pair.value)
    lam_m = S.eigenvalue_derivative(pair.value, y, w, P.rhs,
                                    *S.pencil_derivative(state, m, model, 48, dm=1.0))
    fd_m = (smallest(state, m + h, model=model).value
            - smallest(state, m - h, model=model).value) / (2 * h)
    assert abs(lam_m / fd_m - 1) < 3e-5
    lam_d = S.eigenvalue_derivative(pair.value, y, w, P.rhs, *S.pencil_derivative(
        state, m, model, 48, dU=S.tangent(state)))
    p = state.problem
    fd_d = (smallest(solve(p, state.delta + h, start=state), m, model=model).value
            - smallest(solve(p, state.delta - h, start=state), m, model=model).value) / (2 * h)
    assert abs(lam_d / fd_d - 1) < 3e-5


def test_newton_threshold_is_a_minimum_of_the_neutral_curve():
    r = find_threshold(P0, check=False)
    assert r.method == "newton" and r.m == 7 and not r.edge
    assert r.m - 1 < r.m_continuous < r.m + 1
    ints = {t.m: t.d_w_over_h for t in r.modes}
    assert set(ints) >= {6, 7, 8} and r.d_w_over_h == min(ints.values())
    assert r.d_w_continuous < r.d_w_over_h          # the real minimum lies below every integer
    # lambda_min vanishes at d_w for m*, and at d_w(m_c) for m_c (the neutral curve)
    assert abs(r.eigenpair.value) < 1e-8
    st = solve(P0, r.d_w_continuous, start=r.base_state)
    assert abs(smallest(st, r.m_continuous).value) < 1e-7
    # and m_c is its minimiser: the neighbouring real modes are still stable there
    for dm in (-0.05, 0.05):
        assert smallest(st, r.m_continuous + dm).value > 0


MOLD = [Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=mu).problem()
        for mu in (0.0, 0.32)]
CASES = ([Problem(nu=nu, x0=0.3) for nu in (0.34, 0.47, 0.49, 0.43)]
         + [Problem(nu=0.47, x0=x0) for x0 in (0.1, 0.5)]
         + [Problem(nu=0.47, x0=0.3, A=A) for A in (20.0, 50.0, 100.0)] + MOLD)


def _agree(problem, model, **kw):
    a = find_threshold(problem, model=model, method="newton", check=False, modes=range(3, 15),
                       **kw)
    b = find_threshold(problem, model=model, method="sweep", check=False, modes=range(3, 15),
                       **kw)
    assert a.m == b.m and not a.edge and not b.edge
    assert abs(a.d_w_over_h / b.d_w_over_h - 1) < 1e-6
    both = {t.m: t.d_w_over_h for t in a.modes}
    for t in b.modes:                                # the neighbours agree too
        if t.m in both:
            assert abs(both[t.m] / t.d_w_over_h - 1) < 1e-6


@pytest.mark.parametrize("model", ["coupled", "paper"])
@pytest.mark.parametrize("problem", CASES, ids=lambda p: f"nu{p.nu}-x0{p.x0}-A{p.A}-tau{p.tau:.2f}")
def test_newton_and_sweep_agree_on_the_validation_cases(problem, model):
    """Every threshold case of the README table (stability.validate.threshold_rows),
    both models, at the README's resolution (N = 48, N_base = 96; modes 3..14)."""
    _agree(problem, model)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["coupled", "paper"])
def test_newton_and_sweep_agree_on_the_elite_scan(model):
    from stability.scans import scan
    sheet = Sheet.from_material("elite_double_8", h=0.5e-3, a=0.15, r_ind=1e-3, mu=0.0)
    t = {meth: scan(None, {"mu": np.linspace(0.0, 2.0, 9)}, sheet=sheet, model=model,
                    modes=range(4, 16), check=False, progress=False, method=meth)
         for meth in ("newton", "sweep")}
    assert list(t["newton"].column("m")) == list(t["sweep"].column("m"))
    assert np.allclose(t["newton"].column("d_w_over_h"), t["sweep"].column("d_w_over_h"),
                       rtol=1e-6, atol=0)


def test_minimum_at_the_edge_of_the_modes_is_flagged():
    """--modes 6:9 --tau 1.5: d_w(m) still falls at 9 (m_c ~ 10.2): m* = 9 is an
    edge, never converged; over the default modes the true m* = 10."""
    p = Problem(nu=0.47, x0=0.3, tau=1.5)
    edge = find_threshold(p, modes=range(6, 10))
    assert edge.m == 9 and edge.edge and edge.converged is False
    assert edge.m_continuous > 9.5
    full = find_threshold(p)
    assert full.m == 10 and not full.edge and full.converged is True
    assert abs(full.d_w_over_h - 29.62) < 0.01 and full.d_w_over_h < edge.d_w_over_h
    sweep = find_threshold(p, modes=range(6, 10), method="sweep", check=False)
    assert sweep.m == 9 and sweep.edge and sweep.converged is False


def test_large_friction_on_an_infinite_sheet_raises_N_base_itself():
    """a/l_g = inf, tau = 3: the threshold lies beyond d/h ~ 50, where N_base = 96
    no longer resolves the base state; Newton raises N_base and finds it."""
    r = find_threshold(Problem(nu=0.47, x0=0.3, tau=3.0), modes=range(10, 19), check=False)
    assert 45 < r.d_w_over_h < 60 and r.m in (13, 14, 15) and not r.edge
    assert r.base_state.N > 96 and r.base_state.converged
    assert r.to_dict()["N_base_used"] == r.base_state.N


def test_no_instability_below_the_bound_says_which_bound():
    with pytest.raises(RuntimeError, match=r"d/h = 40.*--d-max"):
        find_threshold(Problem(nu=0.47, x0=0.3, tau=3.0), delta_max=40.0, check=False)


def test_continued_guess_gives_the_same_threshold():
    p = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.5)
    cold = find_threshold(p, check=False)
    warm = find_threshold(p, check=False, guess=(cold.d_w_over_h * 1.02, cold.m_continuous + 0.3))
    assert warm.continued and warm.m == cold.m
    assert math.isclose(warm.d_w_over_h, cold.d_w_over_h, rel_tol=1e-9)
    assert math.isclose(warm.m_continuous, cold.m_continuous, rel_tol=0, abs_tol=1e-5)


def test_table_gives_every_mode():
    r = find_threshold(P0, modes=range(4, 12), table=True, check=False)
    s = find_threshold(P0, modes=range(4, 12), method="sweep", check=False)
    assert [t.m for t in r.modes] == list(range(4, 12))
    for a, b in zip(r.modes, s.modes):
        assert (a.d_w_over_h is None) == (b.d_w_over_h is None)
        if a.d_w_over_h is not None:
            assert abs(a.d_w_over_h / b.d_w_over_h - 1) < 1e-6


def test_the_model_step_survives_a_huge_exponent_from_noisy_eigenvalues():
    """lambda_delta falling 1e6-fold between two close lifts (noise at large
    N) gives p ~ 1e4: the model's root is taken in scaled form (no
    OverflowError), and lies on the Newton side."""
    from types import SimpleNamespace
    from stability.neutral import _model_step
    prev = SimpleNamespace(delta=16.0, lam=5.0, lam_delta=-1e6)
    e = SimpleNamespace(delta=16.02, lam=1.0, lam_delta=-1.0)
    step = _model_step(e, prev)
    assert math.isfinite(step) and step > 0
    ref = SimpleNamespace(delta=10.0, lam=2.0, lam_delta=-2.0)     # p = 1: a / delta - b
    e2 = SimpleNamespace(delta=20.0, lam=0.5, lam_delta=-0.5)
    # lambda = a/delta - b through e2 with slope -0.5: a = 200, b = 9.5; root 200/9.5
    assert _model_step(e2, ref) == pytest.approx(200 / 9.5 - 20.0)
