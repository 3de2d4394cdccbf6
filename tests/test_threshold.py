"""The wrinkling threshold and the frictionless regression against the paper."""
import numpy as np
import pytest

from basestates import MATERIALS, Problem, solve
from basestates.paper import D_W0_OVER_H as PAPER_DW0
from stability import DEFAULTS, find_threshold, smallest


@pytest.fixture(scope="module")
def frictionless():
    return find_threshold(Problem(nu=0.47, x0=0.3))


def test_default_model_is_coupled():
    assert DEFAULTS.model == "coupled"


@pytest.mark.parametrize("material", ["htv4000", "mold_star_15", "elite_double_8", "ecoflex_00_20"])
def test_frictionless_universal_threshold(material):
    """m in {7, 8} and d_w/h within 1.0 of 16.33 for every Table I material's nu."""
    nu = MATERIALS[material]["nu"]
    res = find_threshold(Problem(nu=nu, x0=0.3), modes=range(4, 12), check=False)
    assert res.m in (7, 8)
    assert abs(res.d_w_over_h - PAPER_DW0) < 1.0
    # and pinned to the model's own values (README table), 1e-3 relative
    computed = {"htv4000": 15.80, "mold_star_15": 16.84, "elite_double_8": 17.06,
                "ecoflex_00_20": 16.46}[material]
    assert res.d_w_over_h == pytest.approx(computed, rel=1e-3)


def test_threshold_result_is_consistent(frictionless):
    r = frictionless
    assert r.converged and r.model == "coupled" and r.backend == "dense"
    per_mode = {t.m: t.d_w_over_h for t in r.modes}
    # the per-mode thresholds of the README table (computed independently there)
    for m, d in ((6, 17.462), (7, 16.843), (8, 17.010)):      # the integers around m_c
        assert per_mode[m] == pytest.approx(d, abs=1e-3)
    assert r.m == 7 and r.d_w_over_h == per_mode[7]
    # the eigenvalue of m* vanishes at threshold, other modes are stable there
    assert abs(r.eigenpair.value) < 1e-6
    for m in (r.m - 2, r.m + 3):
        assert smallest(r.base_state, m).value > 0
    # the eigenmode is clamped at both ends
    f = r.eigenpair.f
    assert abs(f[0]) < 1e-10 and abs(f[-1]) < 1e-10 and np.abs(f).max() == pytest.approx(1.0)


def test_threshold_converged_in_N(frictionless):
    """d_w changes by less than 1e-4 relative between N and 3N/2 (and the
    base state's N and 3/2 of it); the eigenvalue is confirmed by the drift ratio."""
    assert frictionless.resolution_change < 1e-4
    assert frictionless.drift < 1e-5


def test_eigenvalue_error_falls_exponentially():
    st = solve(Problem(nu=0.47, x0=0.3), 16.8, N=128)
    ref = smallest(st, 7, N=40).value
    ns = np.array([16, 18, 20])        # beyond N ~ 24 the rounding floor (~1e-8) is reached
    errs = np.array([abs(smallest(st, 7, N=n).value - ref) for n in ns])
    rate = -np.diff(np.log(errs)) / np.diff(ns)
    assert np.all(rate > 0.3) and errs[-1] < 1e-7


def test_paper_model_is_reported_too():
    r = find_threshold(Problem(nu=0.47, x0=0.3), modes=range(4, 10), model="paper", check=False)
    assert r.model == "paper" and r.m == 6
    assert r.d_w_over_h == pytest.approx(13.789, rel=1e-4)      # README: Eq. 29 wrinkles early


def test_continued_start_gives_the_same_threshold(frictionless):
    p = Problem(nu=0.47, x0=0.3, tau=0.3)
    cold = find_threshold(p, modes=range(5, 11), check=False)
    warm = find_threshold(p, modes=range(5, 11), check=False, start=frictionless.base_state)
    assert warm.continued and not cold.continued          # the start was really used
    assert warm.m == cold.m and abs(warm.d_w_over_h - cold.d_w_over_h) < 1e-8 * cold.d_w_over_h


def test_friction_delays_wrinkling(frictionless):
    r = find_threshold(Problem(nu=0.47, x0=0.3, tau=1.0), modes=range(5, 12), check=False)
    assert r.d_w_over_h > frictionless.d_w_over_h and r.m >= frictionless.m


def test_errors():
    with pytest.raises(ValueError, match="m = -1"):
        find_threshold(Problem(), modes=[-1, 5])
    with pytest.raises(ValueError, match="empty"):
        find_threshold(Problem(), modes=[])


def test_result_carries_its_settings(frictionless):
    assert frictionless.settings == DEFAULTS
    assert frictionless.checked and isinstance(frictionless.drift, float)
    assert frictionless.converged is True


def test_unchecked_result_says_so():
    """check=False: no drift ratio, no resolution change, converged unknown
    (None), never the passing numbers of a check that did not run."""
    r = find_threshold(Problem(nu=0.47, x0=0.3), modes=range(6, 9), check=False)
    assert r.drift is None and r.resolution_change is None
    assert r.checked is False and r.converged is None
    d = r.to_dict()
    assert d["drift"] is None and d["resolution_change"] is None
    assert d["converged"] is None and d["checked"] is False
    assert r.settings.check is False and r.settings.modes == (6, 7, 8)


def test_unsorted_modes_give_the_same_threshold():
    a = find_threshold(Problem(nu=0.47, x0=0.3), modes=[8, 6, 7], check=False)
    b = find_threshold(Problem(nu=0.47, x0=0.3), modes=[6, 7, 8], check=False)
    assert a.m_continuous == b.m_continuous and [t.m for t in a.modes] == [6, 7, 8]


def test_a_mode_is_called_stable_only_up_to_where_the_search_proved_it():
    """The sweep over 5..25 stops once m* is bracketed: m = 25 is then stable
    only up to the lift the grid reached, which lies below its own d_w(25)."""
    from stability import find_threshold as ft
    p = Problem(nu=0.47, x0=0.3)
    r = ft(p, method="sweep", modes=range(5, 26), check=False)
    top = {t.m: t for t in r.modes}[25]
    alone = ft(p, method="sweep", modes=[25], check=False).d_w_over_h
    assert top.d_w_over_h is None and top.stable_to == pytest.approx(r.delta_searched)
    assert top.stable_to < alone                      # d_w(25) = 33.2 h lies above it


def test_modes_not_computed_are_absent_not_stable():
    """Method newton without the table computes the integers around m_c only:
    the others are not in the result, and a scan row says they were not
    computed (neither stable nor unstable)."""
    from stability.scans import scan
    p = Problem(nu=0.47, x0=0.32, A=33.5)
    r = find_threshold(p, check=False)
    computed = [t.m for t in r.modes]
    assert set(computed) < set(r.settings.modes) and r.m in computed
    t = scan(p, {"tau": [0.0]}, check=False, progress=False)
    done = t.computed()[0]
    assert [m for m, c in zip(t.modes, done) if c] == computed
    assert not t.stable()[0].any()                    # nothing was proved stable here


def test_newton_past_lift_off_hands_over_to_the_sweep():
    """a/l_g = 9 (Fig. 2's nu, x0): the cold Newton search steps beyond the
    lift where the sheet lifts off (X = 9.15 > 9), yet m = 4 wrinkles first
    at d/h = 9.254 with R = 8.33 < 9; the sweep decides and says so."""
    p = Problem(nu=0.47, x0=0.32, A=9.0, tau=0.0)
    res = find_threshold(p, check=False)
    sweep = find_threshold(p, check=False, method="sweep")
    assert res.method == "sweep" and "stepped past lift-off" in res.fallback
    assert res.m == sweep.m == 4 and res.d_w_over_h == pytest.approx(sweep.d_w_over_h, rel=1e-9)
    assert res.base_state.X < p.A
    assert res.to_dict()["fallback"] == res.fallback
    newton = find_threshold(p, check=False, modes=range(3, 7))   # no lift-off on its way
    assert newton.method == "newton" and newton.fallback == ""
    assert newton.d_w_over_h == pytest.approx(sweep.d_w_over_h, rel=1e-7)


def test_a_sheet_that_lifts_off_first_is_type_ii_by_either_method():
    p = Problem(nu=0.47, x0=0.32, A=5.0, tau=0.0)
    for method in ("newton", "sweep"):
        with pytest.raises(RuntimeError, match="lift-off.*Type II"):
            find_threshold(p, check=False, method=method)


@pytest.mark.parametrize("modes, d_max, m_star, edge", [
    (range(5, 31), 200.0, 7, False),        # the cold start far above m_c: downhill on the curve
    (range(5, 41), 100.0, 7, False),
    (range(20, 27), 200.0, 20, True),       # the minimum below the range: an edge, not d/h ~ 480
    (range(2, 6), 200.0, 5, True),          # above it: an edge, not 'raise N' for m = 2
])
def test_the_newton_search_stays_within_its_bounds_and_says_the_cause(modes, d_max, m_star,
                                                                      edge):
    p = Problem(nu=0.5, x0=0.3)
    res = find_threshold(p, modes=modes, delta_max=d_max, check=False)
    assert res.m == m_star and res.edge == edge
    assert res.fallback == "" and res.delta_searched <= d_max     # no state beyond the bound
    if not edge:
        default = find_threshold(p, check=False)
        assert res.d_w_over_h == pytest.approx(default.d_w_over_h, rel=1e-7)
    else:
        assert res.converged is False


def test_a_newton_search_that_fails_hands_over_to_the_sweep(monkeypatch):
    from pathfollow import NewtonError
    from stability import neutral

    def fails(*args, **kwargs):
        raise NewtonError("mocked: the neutral Newton did not converge")
    monkeypatch.setattr(neutral, "search", fails)
    p = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
    res = find_threshold(p, check=False, modes=range(6, 9))
    assert res.method == "sweep" and "did not converge (mocked" in res.fallback
    assert res.m == 7
