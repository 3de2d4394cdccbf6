"""postbuckling.sector: the det J test function, fold against branch point,
the null vector's harmonic, and the events of a followed branch."""
import numpy as np
import pytest

from basestates import Problem
from postbuckling.bifurcation import locate
from postbuckling.fvk import Discretisation
from pathfollow import Factors
from postbuckling.sector import Event, bordered_sign, det_ratio, log_det, null_wavenumber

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


def test_bordered_sign_tells_a_fold_from_a_branch_point():
    """G = x^2 + p^2 - 1 has a fold at (0, 1): J = 2x changes sign, the
    bordered K = [[2x, 2p], [t_x, t_p]] does not.  G = x (p - x^2) has a
    branch point at (0, 0) on x = 0: J = p and K = [[p, 0], [0, 1]] both
    change sign."""
    fold = [bordered_sign(np.array([[2 * x]]), [2 * p], [1.0], 0.0)
            for x, p in ((0.1, np.sqrt(0.99)), (-0.1, np.sqrt(0.99)))]
    assert np.sign(2 * 0.1) != np.sign(2 * -0.1) and fold[0] == fold[1]
    branch = [bordered_sign(np.array([[p]]), [0.0], [0.0], 1.0) for p in (-0.1, 0.1)]
    assert branch[0] != branch[1]


def test_the_null_vector_at_the_bifurcation_is_the_m_fold_harmonic():
    """At d_w(7) the sector Jacobian of the axisymmetric state is singular in
    cos(7 theta) (harmonic k = 1 of the 7-fold sector), not in 14 or 21."""
    disc = Discretisation(FIG2, 7, 48, 16, 3)
    b = locate(disc, (15.0, 16.5))
    assert null_wavenumber(disc, b.q, b.delta) == 7
    below = locate(Discretisation(FIG2, 14, 48, 16, 2), (15.0, 30.0))     # d_w(14)
    assert below.delta > b.delta       # so 14 is not what goes unstable first in the sector


def test_event_refuses_an_unknown_kind_and_says_what_it_is():
    with pytest.raises(ValueError, match="Event.kind"):
        Event("snap", 28.7, 0.55, 5, True)
    e = Event("fold", 28.709, 0.553, 5, True)
    assert "fold" in e.describe(5) and "snaps" in e.describe(5) and "28.709" in e.describe(5)
    assert "unresolved" not in e.describe(5)
    assert "unresolved state" in Event("fold", 28.709, 0.553, 5, False).describe(5)
    b = Event("bifurcation", 20.0, 0.4, 10, True)
    assert b.to_dict() == {"kind": "bifurcation", "d_over_h": 20.0, "epsilon": 0.4,
                           "wavenumber": 10, "resolved": True, "located": True}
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
    starts unstable within its sector (parity)."""
    from postbuckling import Settings, follow
    b = follow(FIG2, 5, [14.0, 16.0, 17.5], Settings(n_in=48, n_theta=3))
    first = [e for e in b.events if e.wavenumber == 10]
    assert len(first) == 1 and first[0].kind == "bifurcation" and first[0].epsilon == 0.0
    assert first[0].d_over_h < b.d_w_over_h
    assert abs(first[0].d_over_h / linear_d_w[10] - 1) < 3e-3      # 0.2 % at n_in = 48
    assert [s.stable for s in b.steps] == [True, True, False]
    assert b.steps[-1].wrinkled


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


def test_a_zero_at_an_end_of_its_step_is_not_a_located_event():
    """det J's sign flipping at a path point (its smallest singular values at
    the rounding floor of a large grid) puts Brent's zero at an end of the
    step: recorded as not located, described as such, never a stop."""
    from postbuckling.sector import AT_END, inside_step
    assert inside_step(0.5) and inside_step(2 * AT_END) and inside_step(1 - 2 * AT_END)
    assert not inside_step(0.0) and not inside_step(AT_END / 2)
    assert not inside_step(1.0) and not inside_step(1 - AT_END / 2)
    flip = Event("fold", 24.5, 0.52, 0, True, located=False)
    text = flip.describe(7)
    assert "not inside the step" in text and "rounding floor" in text and "snaps" not in text
    assert flip.to_dict()["located"] is False
    assert Event(**flip.to_dict()) == flip
    assert Event("fold", 24.5, 0.52, 0, True).located          # files before the field
