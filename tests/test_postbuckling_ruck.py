"""postbuckling/ruck.py: the 1-D ruck benchmark.  The closed form against its
own equations (quadrature, finite differences), the fold against a direct
minimisation, and the complementarity problem solved by SNES VI on a grid
against the closed form as the grid is refined."""
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from postbuckling import ruck as rk


@pytest.mark.parametrize("T", [4.0, 16.0, 90.0])
def test_the_closed_form_ruck_solves_its_equations(T):
    r = rk.ruck(T)
    assert math.tan(rk.MU) == pytest.approx(rk.MU, rel=1e-12)
    l, k = r.half_length, math.sqrt(T)
    h = 1e-3 * l
    x = np.linspace(0.1 * l, 0.9 * l, 5)
    d4 = (r.w(x - 2 * h) - 4 * r.w(x - h) + 6 * r.w(x) - 4 * r.w(x + h) + r.w(x + 2 * h)) / h ** 4
    d2 = (r.w(x - h) - 2 * r.w(x) + r.w(x + h)) / h ** 2
    np.testing.assert_allclose(d4 + T * d2 + 1, 0, atol=1e-4)      # w'''' + T w'' + 1 = 0
    w1 = lambda y: -r.A * k * math.sin(k * y) - y / T                # noqa: E731
    w2 = -r.A * k * k * math.cos(k * l) - 1 / T
    assert abs(float(r.w(l * (1 - 1e-14)))) < 1e-12 * r.height      # contact at l
    assert abs(w1(l)) < 1e-12 * r.height / l and abs(w2) < 1e-12 * r.height / l ** 2
    assert -r.A * k ** 3 * math.sin(k * l) > 0    # the line reaction -w'''(l-) pushes up
    excess = 2 * integrate.quad(lambda y: 0.5 * w1(y) ** 2, 0, l, epsrel=1e-13)[0]
    assert r.excess == pytest.approx(excess, rel=1e-10)              # (5/6) MU^3 T^(-7/2)
    assert r.height == pytest.approx(float(r.w(0.0)), rel=1e-14) and r.height > 0


@pytest.mark.parametrize("s", [1e-4, 1e-3, 1e-2])
def test_the_fold_is_the_smallest_shortening_with_a_ruck(s):
    T_star, D_star = rk.fold(s)
    found = optimize.minimize_scalar(lambda T: rk.shortening(T, s),
                                     bounds=(0.2 * T_star, 5 * T_star), method="bounded",
                                     options={"xatol": 1e-10 * T_star})
    assert found.x == pytest.approx(T_star, rel=1e-5)
    assert found.fun == pytest.approx(D_star, rel=1e-10)
    assert rk.shortening(0.9 * T_star, s) > D_star < rk.shortening(1.1 * T_star, s)


def test_the_threshold_scales_as_the_compliance_to_the_seven_ninths():
    (_, a), (_, b) = rk.fold(1e-3), rk.fold(1e-2)
    assert math.log(b / a) / math.log(10) == pytest.approx(7 / 9, rel=1e-12)


def test_the_maxwell_point_lies_past_the_fold_and_balances_the_energies():
    s = 1e-3
    T_m, D_m = rk.maxwell(s)
    T_star, D_star = rk.fold(s)
    assert T_m < T_star and D_m > D_star
    assert rk.ruck(T_m).energy(s) == pytest.approx(D_m ** 2 / (2 * s), rel=1e-9)
    # past it the ruck is the lower state
    T = 0.9 * T_m
    assert rk.ruck(T).energy(s) < rk.shortening(T, s) ** 2 / (2 * s)


def test_the_energy_slope_is_the_compression():
    """dE/d Delta = T along the ruck branch (E and Delta both functions of T)."""
    s, T, h = 1e-3, 10.0, 1e-4
    dE = rk.ruck(T + h).energy(s) - rk.ruck(T - h).energy(s)
    dD = rk.shortening(T + h, s) - rk.shortening(T - h, s)
    assert dE / dD == pytest.approx(T, rel=1e-6)


@pytest.mark.parametrize("call, words", [
    (lambda: rk.ruck(0.0), ["T = 0.0", "> 0"]),
    (lambda: rk.ruck(float("nan")), ["T = nan"]),
    (lambda: rk.fold(0.0), ["s = 0.0", "inextensible"]),
    (lambda: rk.fold(-1.0), ["s = -1.0"]),
    (lambda: rk.Strip(40.0, 4), ["n = 4", "at least 8"]),
    (lambda: rk.Strip(float("inf"), 100), ["length = inf"]),
])
def test_bad_input_is_refused_by_name(call, words):
    with pytest.raises(ValueError) as e:
        call()
    for w in words:
        assert w in str(e.value)


petsc = pytest.importorskip


@pytest.mark.slepc
def test_the_vi_finds_the_ruck_and_converges_to_the_closed_form():
    petsc("petsc4py")
    T = 16.0
    r = rk.ruck(T)
    errors = []
    for n in (200, 800, 3200):
        st = rk.Strip(40.0, n)
        w, reason = rk.solve(st, T)
        assert reason > 0
        lifted = st.x[w > 0]
        assert lifted.max() == pytest.approx(r.half_length, abs=2 * st.h + 0.03)
        errors.append(abs(rk.excess_length(st, w) / r.excess - 1))
    assert errors[0] > errors[1] > errors[2] and errors[2] < 2e-4       # measured 1e-4


@pytest.mark.slepc
def test_the_vi_keeps_the_flat_state_and_its_reaction():
    petsc("petsc4py")
    st = rk.Strip(40.0, 200)
    w, _ = rk.solve(st, 16.0, guess=np.zeros(st.n))
    assert np.all(w == 0)                      # p = 1 > 0 everywhere: flat is a solution


@pytest.mark.slepc
def test_the_numerical_fold_is_the_closed_form_threshold():
    petsc("petsc4py")
    s = 1e-2
    _, D_star = rk.fold(s)
    _, Dn = rk.numerical_fold(rk.Strip(40.0, 800), s)
    assert Dn == pytest.approx(D_star, rel=1e-4)                        # measured 4e-5
    assert Dn < D_star                                                   # and from below


@pytest.mark.parametrize("s", [1e-5, 1e-2, 10.0, 300.0])
def test_the_maxwell_point_is_a_fixed_fraction_of_the_fold(s):
    """Every length scales out of the closed form: T_M / T* is one number."""
    T_m, _ = rk.maxwell(s)
    T_ref, _ = rk.maxwell(1e-3)
    assert T_m / rk.fold(s)[0] == pytest.approx(T_ref / rk.fold(1e-3)[0], rel=1e-9)


def test_valid_small_values_are_accepted():
    assert rk.ruck(0.5).half_length == pytest.approx(rk.MU / 0.5 ** 0.5)
    assert rk.Strip(0.5, 8).h == pytest.approx(0.5 / 16)
    with pytest.raises(ValueError, match="length = 0"):
        rk.Strip(0.0, 100)


@pytest.mark.slepc
def test_the_vi_finds_the_ruck_from_another_shape():
    """From the ruck of another compression (longer, taller): SNES moves the
    contact points and ends on the same discrete complementarity solution."""
    petsc("petsc4py")
    st, T = rk.Strip(40.0, 400), 16.0
    w_exact_guess, _ = rk.solve(st, T)
    w, _ = rk.solve(st, T, guess=rk.ruck(0.6 * T).w(st.x))
    np.testing.assert_allclose(w, w_exact_guess, atol=1e-9 * w.max())
    F = rk._operator(st, T) @ w + 1.0                      # its own complementarity
    assert np.abs(np.minimum(w / w.max(), F)).max() < 1e-9 and F.min() > -1e-9
    assert (w > 0).sum() != (rk.ruck(0.6 * T).w(st.x) > 0).sum()      # the active set moved


@pytest.mark.slepc
def test_the_numerical_fold_takes_its_bracket_and_refuses_the_flat_state():
    petsc("petsc4py")
    s = 1e-2
    T_star, _ = rk.fold(s)
    Tn, _ = rk.numerical_fold(rk.Strip(40.0, 400), s, bracket=(0.9 * T_star, 1.1 * T_star))
    assert 0.9 * T_star <= Tn <= 1.1 * T_star
    with pytest.raises(RuntimeError, match="complementarity"):    # rucks below the grid spacing
        rk.numerical_fold(rk.Strip(40.0, 20), s, bracket=(1e5, 2e5))
