"""Adaptive resolution along the branch (Settings.n_theta_max, n_in_max):
the grid grows where a reported step misses a tolerance, and the states
agree with a branch computed on the final grid throughout."""
import numpy as np
import pytest

from basestates import Problem
from postbuckling import Settings, follow, store

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
LIFTS = [14.0, 15.8, 16.5, 17.5, 18.5, 20.0]
#: coarse, with tolerances the coarse radial grid meets (n_in = 40: the energy
#: identity is ~5e-3 there) and an angular one it does not (n_theta = 3)
LOOSE = dict(n_in=40, n_in_max=40, energy_tol=1e-2, tail_tol=1e-3)


@pytest.fixture(scope="module")
def adaptive():
    return follow(FIG2, 7, LIFTS, Settings(n_theta=3, n_theta_max=9, **LOOSE))


def test_the_grid_grows_where_the_angular_tail_asks(adaptive):
    b = adaptive
    assert b.complete and b.converged
    grids = [s.n_theta for s in b.steps]
    assert grids[0] == 3 and grids[-1] > 3 and grids == sorted(grids), grids
    assert all(s.n_theta <= 9 for s in b.steps) and all(s.n_in == 40 for s in b.steps)
    fixed = follow(FIG2, 7, LIFTS, Settings(n_theta=3, **LOOSE).fixed())   # not adapting
    assert not fixed.converged and all(s.n_theta == 3 for s in fixed.steps)


def test_between_sparse_reports_the_grid_follows_the_lift():
    """Lifts 14 and 20 only (the coarse LOOSE grid): the path between them
    grows its angular grid at its own points, where the tails ask, not only
    at the report at 20 (there the last two points would be moved, near 19)."""
    b = follow(FIG2, 7, [14.0, 20.0], Settings(n_theta=3, n_theta_max=9, **LOOSE))
    assert b.complete and b.converged
    early = [p for p in b.path if p.delta < 18.0 and p.n_theta > 3]
    assert early, [(round(p.delta, 2), p.n_theta) for p in b.path]
    coarse = [p.delta for p in b.path if p.n_theta == 3]
    assert max(coarse) < 18.0


def test_the_adapted_states_are_those_of_the_final_grid(adaptive):
    fine = follow(FIG2, 7, LIFTS, Settings(n_theta=9, **LOOSE).fixed())
    for a, f in zip(adaptive.steps, fine.steps):
        assert a.d_over_h == f.d_over_h
        assert a.F_tilde == pytest.approx(f.F_tilde, rel=2e-5)
        assert a.amplitude_over_h == pytest.approx(f.amplitude_over_h, abs=2e-4)


def test_a_branch_of_several_grids_is_stored_and_resumed(adaptive, tmp_path):
    path = tmp_path / "b.h5"
    store.create(path, adaptive)
    back = store.read(path)
    assert [(s.n_theta, s.d_over_h) for s in back.steps] == \
        [(s.n_theta, s.d_over_h) for s in adaptive.steps]
    for s, t in zip(back.steps, adaptive.steps):
        assert np.array_equal(s.q, t.q) and np.array_equal(s.theta, t.theta)
    assert [p.n_theta for p in back.path] == [p.n_theta for p in adaptive.path]
    partial = []
    settings = Settings(n_theta=3, n_theta_max=9, **LOOSE)
    follow(FIG2, 7, LIFTS[:4], settings, on_step=partial.append)
    half = partial[-1]
    # continue a partial branch of the full range: the same states at the end
    cut = type(half)(half.problem, half.m, settings, tuple(LIFTS), half.d_w_over_h,
                     half.supercritical, half.pitchfork, half.amplitude_coefficient,
                     half.amplitude_exponent, half.steps[:4], half.path, False, "",
                     half.events)
    resumed = follow(FIG2, 7, LIFTS, settings, resume=cut)
    assert resumed.converged
    assert [s.F_tilde for s in resumed.steps] == pytest.approx(
        [s.F_tilde for s in adaptive.steps], rel=1e-7)


def test_the_largest_grid_is_refused_below_the_start():
    with pytest.raises(ValueError, match="n_theta_max = 4 is below n_theta = 6"):
        Settings(n_theta_max=4)


def test_the_default_largest_grid_and_a_fixed_one():
    from postbuckling.settings import CEILINGS
    d = Settings()
    assert d.adapts and d.dealias
    assert (d.largest_n_theta, d.largest_n_in) == (CEILINGS["n_theta_max"], CEILINGS["n_in_max"])
    big = Settings(n_theta=CEILINGS["n_theta_max"] + 2, n_in=150)   # above the ceilings
    assert (big.largest_n_theta, big.largest_n_in) == (CEILINGS["n_theta_max"] + 2, 150)
    assert not big.adapts
    fixed = Settings(n_theta=8).fixed()
    assert not fixed.adapts and (fixed.largest_n_theta, fixed.largest_n_in) == (8, 64)
    assert Settings(n_theta=8, n_theta_max=10).fixed() == fixed
    assert Settings(n_in_max=80).with_(n_theta_max=6).adapts      # n_in may still grow


def test_the_energy_identity_grows_n_in_when_n_theta_may_not():
    b = follow(FIG2, 7, [14.0, 16.5, 17.5],
               Settings(n_in=40, n_theta=5, n_theta_max=5, n_in_max=64, energy_tol=3e-3,
                        tail_tol=1e-2))
    assert b.converged
    assert [(s.n_in, s.n_out, s.n_theta) for s in b.steps] == [(40, 24, 5), (50, 30, 5),
                                                                (50, 30, 5)]


def test_an_identity_that_a_radial_growth_does_not_lower_grows_the_angular_grid(monkeypatch):
    """A wrinkled lift whose energy identity alone fails and is limited by
    the angular grid (mocked: 5e-3 below 7 angular points, 1e-6 from 7 on,
    tails met): the first growth is radial (n_in x 5/4), the identity does
    not fall, so the next is angular, and the lift converges on (50, 7); a
    growth that ignored the response would have run n_in on to n_in_max."""
    from dataclasses import replace
    import postbuckling.continuation as pc
    real = pc.reported_step

    def angular_limited(disc, sol, wrinkled, settings, *args, **kwargs):
        step = real(disc, sol, wrinkled, settings, *args, **kwargs)
        if not wrinkled:
            return step
        gap = 5e-3 if disc.n_theta < 7 else 1e-6
        return replace(step, energy_gap=gap, radial_tail=1e-9, angular_tail=1e-9,
                       converged=gap <= settings.energy_tol)
    monkeypatch.setattr(pc, "reported_step", angular_limited)
    b = follow(FIG2, 7, [14.0, 16.5],
               Settings(n_in=40, n_theta=5, n_theta_max=9, n_in_max=96, energy_tol=3e-3,
                        tail_tol=1e-2))
    assert b.complete and b.converged
    assert [(s.n_in, s.n_theta) for s in b.steps] == [(40, 5), (50, 7)]


def test_which_way_the_identity_grows_the_grid():
    from postbuckling.continuation import angular_next
    from postbuckling.fvk import Discretisation
    from postbuckling.indicators import Indicators
    s = Settings()
    coarse, radial, angular = (Discretisation(FIG2, 7, n, 24, t) for n, t in
                               ((64, 6), (80, 6), (64, 8)))
    alone, tail = Indicators(1e-3, 1e-9, 1e-9), Indicators(1e-3, 1e-9, 1e-3)
    assert angular_next(alone, (1.5e-3, coarse), radial, s)     # radial growth, no fall
    assert not angular_next(alone, (2.5e-3, coarse), radial, s)  # it fell below half
    assert not angular_next(alone, None, radial, s)             # first measured
    assert not angular_next(tail, (1.5e-3, coarse), radial, s)  # a tail fails too
    assert not angular_next(alone, (1.5e-3, coarse), angular, s)  # the growth was angular
    assert not angular_next(alone, (1.5e-3, coarse), coarse, s)   # no growth at all
    # the angular growth for the identity: by a quarter (at least 2), to the ceiling
    from postbuckling.continuation import _grown
    from state_helpers import manufactured
    wide = Discretisation(FIG2, 7, 64, 24, 40)
    q = manufactured(wide, 1e-6, FAST)
    for top, n_theta in ((60, 50), (46, 46)):
        g = _grown(wide, q, alone, Settings(n_theta_max=top, n_in_max=96), angular=True)
        assert (g.n_in, g.n_theta) == (64, n_theta)
    g = _grown(wide, q, alone, Settings(n_theta_max=60, n_in_max=64))      # n_in at its top
    assert (g.n_in, g.n_theta) == (64, 50)


#: the manufactured state's decays: the tails these give at (64, 24, 6)
FAST, SLOW = 10 ** -0.75, 10 ** -0.25       # angular: the last harmonic 1e-3, 1e-1 of the first
RADIAL = 10 ** (-3 / 63)                    # radial: the last row of W 1e-3 of the first


@pytest.mark.parametrize("gap, radial, angular, decays, grid", [
    # the angular tail: n_theta to where the decay puts the last harmonic at
    # 1e-5 (0.1 tail_tol): 10^-0.75 per harmonic from 1e-3 at k = 5 -> k = 8
    (1e-6, 1e-9, 1e-3, (1e-6, FAST), (64, 24, 9)),
    (1e-6, 1e-9, 1e-1, (1e-6, SLOW), (64, 24, 12)),     # at most + 6 in a pass
    (1e-3, 1e-9, 1e-6, (1e-6, FAST), (80, 30, 6)),      # the energy identity alone: x 5/4
    # the radial tail: the decay asks for ~106 rows; at most x 3/2 (and n_in_max)
    (1e-6, 1e-3, 1e-6, (RADIAL, FAST), (96, 36, 6)),
    (1e-3, 1e-9, 1e-3, (1e-6, FAST), (64, 24, 9)),      # both: the angular tail first
    (1e-6, 1e-9, 1e-6, (1e-6, FAST), None),             # resolved: nothing grows
])
def test_which_way_the_grid_grows(gap, radial, angular, decays, grid):
    from postbuckling.continuation import _grown
    from postbuckling.fvk import Discretisation
    from postbuckling.indicators import Indicators
    from state_helpers import manufactured
    disc = Discretisation(FIG2, 7, 64, 24, 6)
    q, ind = manufactured(disc, *decays), Indicators(gap, radial, angular)
    g = _grown(disc, q, ind, Settings(n_theta_max=16, n_in_max=96))
    assert (None if g is None else (g.n_in, g.n_out, g.n_theta)) == grid
    at_max = _grown(disc, q, ind, Settings(n_theta_max=6, n_in_max=64))
    assert at_max is None
    if gap > 1e-4 and angular <= 1e-4:          # n_in at its maximum: n_theta instead
        g = _grown(disc, q, ind, Settings(n_theta_max=16, n_in_max=64))
        assert (g.n_in, g.n_theta) == (64, 8)
    if gap > 1e-4 and angular <= 1e-4 and radial <= 1e-4:   # radial growth did not help
        g = _grown(disc, q, ind, Settings(n_theta_max=16, n_in_max=96), angular=True)
        assert (g.n_in, g.n_out, g.n_theta) == (64, 24, 8)
