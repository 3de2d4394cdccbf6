"""postbuckling.secondary: sign changes between steps, and the record's round trip."""
import pytest

from postbuckling.secondary import BranchStability, Secondary, StepStability, _secondaries
from postbuckling.spectra import BlockVerdict


def _step(d, lows, wrinkled=True, harmonics=(8, 7, 6)):
    return StepStability(d, wrinkled, tuple(BlockVerdict(j, (lo,), lo, h, 0.0, None)
                                            for j, (lo, h) in enumerate(zip(lows, harmonics))))


def test_a_sign_change_between_wrinkled_steps_is_a_secondary_bifurcation():
    steps = [_step(15.0, (0.1, -0.2, 0.1), wrinkled=False),     # axisymmetric: not listed
             _step(16.0, (0.1, -0.1, 0.1)),
             _step(17.0, (0.1, 0.1, 0.1)),                       # j = 1 regains at 16.5
             _step(18.0, (0.1, 0.1, -0.3)),                      # j = 2 loses at 17.25
             _step(19.0, (0.2, 0.1, -0.1))]
    out = _secondaries(steps)
    assert [(e.bloch, e.kind) for e in out] == [(1, "regains"), (2, "loses")]
    assert out[0].d_over_h == pytest.approx(16.5) and out[0].bracket == (16.0, 17.0)
    assert out[0].stable_after and not out[0].first and out[0].harmonic == 7
    assert out[1].d_over_h == pytest.approx(17.25) and out[1].first
    assert not out[1].stable_after and out[1].harmonic == 6
    assert "loses stability in Bloch block j = 2" in out[1].describe(8)
    assert "the first loss" in out[1].describe(8) and "unstable after the step at d/h = 18" in out[1].describe(8)


def test_no_sign_change_no_event_and_the_record_round_trips():
    steps = (_step(16.0, (0.1, 0.2, 0.3)), _step(17.0, (0.2, 0.1, 0.05)))
    assert _secondaries(steps) == ()
    rec = BranchStability(6, "scipy", steps, (Secondary(16.5, (16.0, 17.0), 1, 7, "loses",
                                                        False, True),))
    back = BranchStability.from_dict(rec.to_dict())
    assert back == rec and back.steps[0].stable
    with pytest.raises(ValueError, match="Secondary.kind"):
        Secondary(16.5, (16.0, 17.0), 1, 7, "jumps", False, True)


def test_a_located_secondary_bifurcation_is_where_the_block_changes_sign():
    """The 8-fold branch regains stability against harmonic 7 (block 1)
    between two coarse steps; the located lift splits states whose block-1
    eigenvalue has opposite signs 1e-3 h either side."""
    from basestates import Problem
    from postbuckling import Settings, follow
    from postbuckling.newton import solve
    from postbuckling.secondary import along
    from postbuckling.spectra import verdicts
    coarse = Settings(n_in=40, n_theta=4, energy_tol=1e-2, tail_tol=0.1)
    br = follow(Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0), 8, [15.9, 16.7], coarse)
    rec = along(br, k=4)
    (e,) = [x for x in rec.secondary if x.bloch == 1]
    assert e.located and e.kind == "regains" and 15.9 < e.d_over_h < 16.7
    disc = br.grid(br.steps[0])
    qa, qb = br.steps[0].q, br.steps[1].q
    signs = []
    for d in (e.d_over_h - 1e-3, e.d_over_h + 1e-3):
        q = solve(disc, qa + (d - 15.9) / 0.8 * (qb - qa), d).q
        signs.append(verdicts(disc, q, d, 4, blocks=(1,))[0].lowest)
    assert signs[0] < 0 < signs[1]
    interpolated = along(br, k=4, locating=False).secondary
    assert not interpolated[0].located and "not located" in interpolated[0].describe(8)
    assert abs(interpolated[0].d_over_h - e.d_over_h) < 0.4
