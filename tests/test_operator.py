"""The m-mode operator: classical buckling checks, both models, errors."""
import numpy as np
import pytest
from scipy.special import jn_zeros

from basestates import Problem, solve
from stability import Profile, assemble, load_multiplier


def disk(x_in=0.0):
    return Profile(np.linspace(x_in, 1.0, 3), -1.0, -1.0)


@pytest.mark.parametrize("m", [0, 1, 2, 3, 5])
def test_clamped_disk_under_uniform_compression(m):
    """Lambda = j_{m+1,1}^2 (14.6820 for m = 0, 40.7065 for m = 2)."""
    exact = jn_zeros(m + 1, 1)[0] ** 2
    assert abs(load_multiplier(disk(), m, N=16) / exact - 1) < 1e-8


def test_disk_values_quoted_in_issue():
    assert abs(load_multiplier(disk(), 0, N=16) - 14.6820) < 1e-4
    assert abs(load_multiplier(disk(), 2, N=16) - 40.7065) < 1e-4


@pytest.mark.parametrize("m", [2, 3, 5])
def test_thin_annulus_approaches_the_disk(m):
    """A clamp at a small inner radius eps: Lambda -> j_{m+1,1}^2 as eps -> 0 (m >= 2)."""
    exact = jn_zeros(m + 1, 1)[0] ** 2
    errs = [abs(load_multiplier(disk(eps), m, N=40) / exact - 1) for eps in (0.1, 0.03, 0.01)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 2e-3


def test_disk_converges_with_N():
    exact = jn_zeros(3, 1)[0] ** 2
    errs = [abs(load_multiplier(disk(), 2, N=n) / exact - 1) for n in (10, 11, 12)]
    assert errs[1] < 0.1 * errs[0] and errs[2] < 0.1 * errs[1] and errs[2] < 1e-10


def test_bring_your_own_profile_matches_base_state():
    """A sampled profile on Chebyshev points gives the base state's eigenvalue."""
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    d = st.lifted(st.x)
    prof = Profile(st.x, d["sigma_rr"], d["sigma_tt"], d["slope"], d["curvature"], nu=0.47)
    from stability import smallest
    for model in ("paper", "coupled"):
        a = smallest(st, 7, model=model).value
        b = smallest(prof, 7, model=model).value
        assert abs(a - b) < 1e-8 * max(1, abs(a))
    # a spline through uniform samples: fourth-order accurate, close but not exact
    xs = np.linspace(st.problem.x0, st.X, 400)
    ds = st.lifted(xs)
    sp = Profile(xs, ds["sigma_rr"], ds["sigma_tt"])
    assert abs(smallest(sp, 7, model="paper").value - smallest(st, 7, model="paper").value) < 1e-4


def test_models_differ_by_the_coupling():
    """The coupled model adds the membrane stiffness of the perturbed stress:
    lambda_coupled > lambda_paper at the same state."""
    from stability import smallest
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    for m in (5, 7, 10):
        assert smallest(st, m, model="coupled").value > smallest(st, m, model="paper").value


def test_reduced_pencil_has_only_finite_eigenvalues():
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    for model in ("paper", "coupled"):
        P = assemble(st, 7, model=model, N=32, full=True)
        assert P.lhs.shape == (28, 28)
        assert np.linalg.cond(P.rhs) < 1e12        # rhs invertible: no infinite eigenvalue
        K, M = P.full
        assert np.linalg.matrix_rank(M) == 28       # the unreduced M is singular


def test_finite_sheet_phi_condition_fades_like_a_power_of_X_over_A():
    """The free edge at A enters phi through the growing solutions x^m,
    x^(m+2), whose weight is ~ (X/A)^(2m - 2): visible for m = 2, negligible
    for m = 7."""
    from stability import smallest
    st = solve(Problem(nu=0.47, x0=0.3, A=30.0), 14.0)
    diffs = {}
    for m in (2, 7):
        a = smallest(st, m, model="coupled").value
        P = assemble(st, m, model="coupled", N=48, A=np.inf)
        b = np.linalg.eigvals(np.linalg.solve(P.rhs, P.lhs)).real.min()
        diffs[m] = abs(a - b) / abs(a)
    assert diffs[2] > 1e-2 and diffs[7] < 1e-3 * diffs[2]


@pytest.mark.parametrize("kw,match", [
    (dict(m=-1), "m = -1"),
    (dict(m=7, N=6), "N = 6"),
    (dict(m=1, model="coupled"), "m >= 2"),
    (dict(m=7, model="fancy"), "model"),
])
def test_operator_errors(kw, match):
    st = solve(Problem(), 4.0)
    with pytest.raises(ValueError, match=match):
        assemble(st, **kw)


def test_unconverged_base_state_is_refused():
    st = solve(Problem(), 16.0, N=24)          # unresolved: tail ~ 1e-4
    assert not st.converged
    with pytest.raises(ValueError, match="did not converge"):
        assemble(st, 7)


def test_coupled_profile_needs_curvature():
    with pytest.raises(ValueError, match="slope"):
        assemble(Profile(np.linspace(0.3, 5, 4), 1.0, -1.0, nu=0.4), 7, model="coupled")


def _jets(p, x):
    """(g, g', g'', g''') of g = x^p at x."""
    return np.array([x ** p, p * x ** (p - 1), p * (p - 1) * x ** (p - 2),
                     p * (p - 1) * (p - 2) * x ** (p - 3)])


@pytest.mark.parametrize("m", [2, 3, 7])
@pytest.mark.parametrize("A_over_X", [1.05, 1.5, 4.0, np.inf])
def test_outer_rows_are_the_free_edge_michell_fields(m, A_over_X):
    """The flat region's phi = g(r) cos(m theta), g a combination of r^m,
    r^-m, r^(m+2), r^(2-m) (biharmonic), with sigma_rr = g'/r - m^2 g/r^2 = 0
    and sigma_rtheta = m (g/r)' = 0 at the free edge r = A (decaying at
    A = inf): the rows annihilate exactly these fields' jets at X, and no
    other (the regular inner field r^m is refused)."""
    from scipy.linalg import null_space

    from stability import operator as op
    X = 12.0
    A = X * A_over_X
    if np.isinf(A):
        fields = [(_jets(p, X), np.abs(_jets(p, X))) for p in (-m, 2 - m)]
    else:
        # g = sum c_p (r / A)^p; at the edge sigma_rr A^2 = sum c_p (p - m^2) and
        # (g / r)' A^2 = sum c_p (p - 1)
        powers = [m, -m, m + 2, 2 - m]
        E = np.array([[p - m * m for p in powers], [p - 1.0 for p in powers]])
        terms = [[c * _jets(p, X) / A ** p for c, p in zip(col, powers)]
                 for col in null_space(E).T]
        fields = [(sum(t), sum(np.abs(x) for x in t)) for t in terms]
    rows = op._phi_outer_rows(m, X, A)
    assert rows.shape == (2, 4)
    for g, size in fields:              # zero to the rounding of the terms' sum
        assert np.abs(rows @ g).max() < 1e-13 * np.abs(rows).max() * size.max()
    inner = _jets(m, X)
    assert np.abs(rows @ inner).max() > 1e-3 * np.abs(rows).max() * np.abs(inner).max()


@pytest.mark.parametrize("m", [2, 3, 7])
def test_inner_rows_are_the_regular_michell_fields(m):
    from stability import operator as op
    x0 = 0.3
    rows = op._phi_inner_rows(m, x0)
    for p in (m, m + 2):
        g = _jets(p, x0)
        assert np.abs(rows @ g).max() < 1e-12 * np.abs(rows).max() * np.abs(g).max()
    g = _jets(-m, x0)                                        # singular at the centre
    assert np.abs(rows @ g).max() > 1e-3 * np.abs(rows).max() * np.abs(g).max()
