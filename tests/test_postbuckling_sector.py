"""postbuckling.sector: the sector pencil's eigenvalues (against the linear
toolkit), the det J test function of the harmonic watch, fold against
branch point, and the events of a followed branch."""
import numpy as np
import pytest

import basestates
from basestates import Problem
from postbuckling.axisymmetric import axisymmetric_branch, spread
from postbuckling.bifurcation import locate
from postbuckling.fvk import Discretisation, jacobian
from pathfollow import Factors
from pathfollow import Point
from postbuckling.sector import (Analyses, Event, det_ratio, lift_direction, log_det,
                                 sector_spectrum)
from stability import eigen
from stability.operator import assemble

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


def test_the_det_ratio_is_linear_in_the_crossing_eigenvalue():
    """g = det J / |det J_a| for J = diag(2 ... 2, t) of 400 unknowns: t / t_a,
    linear through the zero (|det|^(1/n) would be a step there), no overflow
    (|det| = 2^399 |t|), and the same from the LU factors."""
    def J(t):
        return np.diag(np.r_[np.full(399, 2.0), t])
    ref = log_det(J(1e-2))[1]
    ts = (-1e-2, -1e-4, 0.0, 1e-4, 1e-2)
    values = [det_ratio(J(t), ref) for t in ts]
    assert values == pytest.approx([t / 1e-2 for t in ts], rel=1e-10, abs=1e-14)
    assert values[2] == 0.0
    assert log_det(J(-3.0)) == pytest.approx((-1.0, 399 * np.log(2) + np.log(3)))
    assert log_det(Factors.of(J(-3.0)))[0] == -1.0
    assert det_ratio(Factors.of(J(5e-3)), ref) == pytest.approx(0.5, rel=1e-10)


def test_the_lift_direction_tells_a_fold_from_a_branch_point():
    """G = x^2 + p^2 - 1 has a fold at (0, 1): along the chord (row x) the
    tangent's p-component -x/p changes sign.  G = x (p - x^2) has a branch
    point at (0, 0) on x = 0 (J = p changes sign): along the chord (row p)
    the p-component stays 1."""
    fold = [lift_direction(np.array([[2 * x]]), [2 * p], [1.0], 0.0)
            for x, p in ((0.1, np.sqrt(0.99)), (-0.1, np.sqrt(0.99)))]
    assert fold == pytest.approx([-0.1 / np.sqrt(0.99), 0.1 / np.sqrt(0.99)])
    branch = [lift_direction(np.array([[p]]), [0.0], [0.0], 1.0) for p in (-0.1, 0.1)]
    assert branch == pytest.approx([1.0, 1.0])


def _toolkit(base, m, count=2):
    P = assemble(base, m, model="coupled", N=64)
    s = eigen.solve(P.lhs, P.rhs, "dense")
    return np.sort(s.values[np.abs(s.values.imag) < 1e-8].real)[:count]


def test_the_sector_pencil_holds_the_toolkit_eigenvalues_of_its_harmonics():
    """At an axisymmetric state the sector pencil's eigenvalues nearest zero
    are the linear toolkit's eigenvalues of the harmonics 0, m, 2m, ...: at
    d/h = 14 (below d_w(7) = 15.4) the lowest is that of m = 7, positive,
    and 7's second is among the four nearest zero (with two of harmonic 0;
    14's lowest, 5.2, is further up); the Jacobian given gives the same."""
    d = 14.0
    disc = Discretisation(FIG2, 7, 96, 24, 3)
    q = spread(disc, axisymmetric_branch(disc.with_theta(1), [d])[0].q)
    base = basestates.solve(FIG2, d)
    s = sector_spectrum(disc, q, d)
    lam7 = _toolkit(base, 7)
    assert s.harmonic == 7 and s.stable and len(s.values) == 6 == len(s.harmonics)
    assert s.lowest == pytest.approx(lam7[0], rel=2e-5)
    assert np.abs(np.array(s.values) - lam7[1]).min() < 2e-5 * lam7[1]
    again = sector_spectrum(disc, q, d, jacobian(disc, q, d))
    assert again.lowest == pytest.approx(s.lowest, rel=1e-9)


def test_analyses_compute_each_state_once_and_only_that_state(monkeypatch):
    """The watch's and the reported step's (J, spectrum) come from one
    assembly per state: a state seen again (an equal Point) is not
    recomputed, another state is, and the values are the state's own."""
    from postbuckling import sector
    d = 14.0
    disc = Discretisation(FIG2, 7, 40, 16, 3)
    q = spread(disc, axisymmetric_branch(disc.with_theta(1), [d])[0].q)
    J_ref, s_ref = jacobian(disc, q, d), sector_spectrum(disc, q, d)
    calls = []
    real = sector.jacobian
    monkeypatch.setattr(sector, "jacobian", lambda *a: calls.append(a[2]) or real(*a))
    memo = Analyses(disc, keep=2)
    J, s = memo(Point(d, q))
    assert memo(Point(d, q.copy()))[1] is s and len(calls) == 1
    assert np.array_equal(J, J_ref)
    assert s.values == pytest.approx(s_ref.values, rel=1e-9)
    other = q.copy()
    other[0] += 1e-3
    assert memo(Point(d, other))[1] is not s and len(calls) == 2
    memo(Point(d + 0.1, q))
    memo(Point(d, q))                       # evicted (keep = 2): computed again
    assert len(calls) == 4
    spectra = []
    monkeypatch.setattr(sector, "sector_spectrum", lambda *a: spectra.append(1))
    assert memo.jacobian(Point(d, q)) is memo(Point(d, q))[0] and len(calls) == 4
    assert not np.array_equal(memo.jacobian(Point(d, other)), J_ref)   # its own state's
    assert len(calls) == 5 and spectra == []     # not kept: J alone, no spectrum


def test_the_lowest_sector_eigenvalue_crosses_zero_at_the_bifurcation():
    """At d_w(7) the lowest eigenvalue of the 7-fold sector's pencil is zero
    (to the location's tolerance, against its size below and above) and its
    mode is cos(7 theta), not 14 or 21; it is negative above."""
    disc = Discretisation(FIG2, 7, 48, 16, 3)
    b = locate(disc, (15.0, 16.5))
    at = sector_spectrum(disc, b.q, b.delta)
    one = disc.with_theta(1)
    below, above = (sector_spectrum(disc, spread(disc, axisymmetric_branch(one, [d])[0].q), d)
                    for d in (b.delta - 0.3, b.delta + 0.3))
    assert at.harmonic == 7 and below.harmonic == 7 and above.harmonic == 7
    assert below.lowest > 0 > above.lowest
    assert abs(at.lowest) < 1e-4 * min(below.lowest, -above.lowest)
    below14 = locate(Discretisation(FIG2, 14, 48, 16, 2), (15.0, 30.0))     # d_w(14)
    assert below14.delta > b.delta     # so 14 is not what goes unstable first in the sector


def test_event_refuses_an_unknown_kind_and_says_what_it_is():
    with pytest.raises(ValueError, match="Event.kind"):
        Event("snap", 28.7, 0.55, 5, True)
    e = Event("fold", 28.709, 0.553, 5, True)
    assert "fold" in e.describe(5) and "snaps" in e.describe(5) and "28.709" in e.describe(5)
    assert "unresolved" not in e.describe(5)
    assert "unresolved state" in Event("fold", 28.709, 0.553, 5, False).describe(5)
    b = Event("bifurcation", 20.0, 0.4, 10, True)
    assert b.to_dict() == {"kind": "bifurcation", "d_over_h": 20.0, "epsilon": 0.4,
                           "wavenumber": 10, "resolved": True}
    assert "a secondary bifurcation inside the sector" in b.describe(5)
    assert "snaps" not in b.describe(5) and "10-fold harmonic" in b.describe(5)
    assert e.describe(5).startswith("a fold: the m-fold branch turns back in d")
    assert "raise --n-theta and --n-in" in Event("fold", 28.7, 0.5, 5, False).describe(5)


@pytest.fixture(scope="module")
def linear_d_w():
    from stability import find_threshold
    res = find_threshold(FIG2, modes=range(5, 11), table=True, check=False)
    return {t.m: t.d_w_over_h for t in res.modes}


def test_the_5_fold_sector_reports_its_10_fold_harmonic_first(linear_d_w):
    """In the 5-fold sector the 10-fold harmonic goes unstable on the
    axisymmetric branch before the 5-fold one (linear: d_w(10) = 16.86 <
    d_w(5) = 17.00): an event at the linear d_w(10), and the 5-fold branch
    starts unstable within its sector (the lowest eigenvalue, harmonic 10)."""
    from postbuckling import Settings, follow
    b = follow(FIG2, 5, [14.0, 16.0, 17.5], Settings(n_in=48, n_theta=3))
    first = [e for e in b.events if e.wavenumber == 10]
    assert len(first) == 1 and first[0].kind == "bifurcation" and first[0].epsilon == 0.0
    assert first[0].d_over_h < b.d_w_over_h
    assert abs(first[0].d_over_h / linear_d_w[10] - 1) < 3e-3      # 0.2 % at n_in = 48
    assert [s.stable for s in b.steps] == [True, True, False]
    assert b.steps[-1].wrinkled and b.steps[-1].sector_harmonic == 10
    assert [s.stable for s in b.steps] == [s.sector_lowest > 0 for s in b.steps]


def test_the_7_fold_branch_starts_stable_and_its_sector_is_quiet():
    from postbuckling import Settings, follow
    b = follow(FIG2, 7, [14.0, 15.8], Settings(n_in=48, n_theta=3))
    assert b.events == () and [s.stable for s in b.steps] == [True, True]
    assert b.steps[-1].wrinkled


def test_a_fold_ends_the_path_and_says_it_is_unresolved():
    """The 5-fold branch turns back in d (coarse: near d/h = 26.7, where its
    states are far from resolved): the path stops there, the event and the
    message say so, and the branch is not complete (exit 1)."""
    from postbuckling import Settings, follow
    coarse = Settings(n_in=40, n_theta=4, dealias=False).fixed()     # collocated, fixed
    b = follow(FIG2, 5, [14.0, 20.0, 26.0, 30.0], coarse)
    fold = [e for e in b.events if e.kind == "fold"]
    assert len(fold) == 1 and not b.complete and "fold" in b.message
    assert 26.0 < fold[0].d_over_h < 30.0 and not fold[0].resolved
    assert "unresolved state" in b.message
    assert max(s.d_over_h for s in b.steps) <= fold[0].d_over_h


def test_a_folds_resolution_is_its_tails_not_the_energy_identity(monkeypatch):
    """At a fold in delta the energy identity is not defined (dq/d delta
    diverges there): the fold event's ``resolved`` is its coefficient tails'
    (indicators.tails_only), a bifurcation's every indicator.  With the
    identity made to fail everywhere and the tails to pass, the coarse
    5-fold branch's fold (an artefact of n_theta = 4, see above) is resolved
    and its bifurcation is not; tails_only is the state's spectra tails."""
    import postbuckling.sector as sector
    from postbuckling import Settings, follow
    from postbuckling.indicators import Indicators, spectra, tails_only
    seen = []

    def tails(disc, q):
        seen.append(tails_only(disc, q))
        assert seen[-1].energy_gap is None
        assert (seen[-1].radial_tail, seen[-1].angular_tail) == spectra(disc, q).tails()
        return Indicators(None, 0.0, 0.0)
    monkeypatch.setattr(sector, "tails_only", tails)
    monkeypatch.setattr(sector, "indicators", lambda *a, **k: Indicators(1.0, 0.0, 0.0))
    b = follow(FIG2, 5, [26.0, 30.0],
               Settings(n_in=40, n_theta=4, dealias=False).fixed())
    kinds = {e.kind: e.resolved for e in b.events}
    assert kinds == {"bifurcation": False, "fold": True} and len(seen) == 1
    assert "unresolved" not in b.message
    settings = Settings(tail_tol=1e-3)
    assert Indicators(None, 1e-4, 1e-4).failed(settings) == []
    assert [f[0] for f in Indicators(None, 1e-4, 2e-3).failed(settings)] == ["angular_tail"]


def test_the_count_of_negative_eigenvalues_sees_a_crossing_on_an_unstable_state():
    """One eigenvalue crossing zero while another is negative already: the
    lowest keeps its sign, the count in the common window changes by one,
    and the eigenvalue nearest zero is the one that crossed."""
    from postbuckling.sector import SectorSpectrum
    a = SectorSpectrum((-0.9, 0.01, 0.3, 0.7), (15, 10, 5, 0), np.zeros((3, 4)), 0.75)
    b = SectorSpectrum((-0.88, -0.02, 0.31, 1.2), (15, 10, 5, 0), np.zeros((3, 4)), 1.25)
    window = min(a.radius, b.radius)
    assert not a.stable and not b.stable
    assert (a.negatives(window), b.negatives(window)) == (0, 1)    # -0.9 is 0.85 off
    assert a.values[a.critical] == 0.01 and b.values[b.critical] == -0.02
    assert b.negatives(0.9) == 2 and b.negatives(0.5) == 1 and b.negatives(0.01) == 0
