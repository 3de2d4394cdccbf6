"""postbuckling.secondary: sign changes between steps, and the record's round trip."""
from dataclasses import replace

import pytest

from postbuckling.secondary import BranchStability, Secondary, StepStability, sign_changes
from postbuckling.spectra import BlockVerdict


def _step(d, lows, wrinkled=True, harmonics=(8, 7, 6)):
    return StepStability(d, wrinkled, tuple(BlockVerdict(j, (lo,), lo, h, 0.0, 1e-9 * (j == 0))
                                            for j, (lo, h) in enumerate(zip(lows, harmonics))))


def test_a_sign_change_between_wrinkled_steps_is_a_secondary_bifurcation():
    steps = [_step(15.0, (0.1, -0.2, -0.3), wrinkled=False),    # axisymmetric: not listed
             _step(15.5, (0.1, -0.1, 0.1)),                      # (j = 2 changed sign here)
             _step(16.0, (0.1, 0.1, 0.1), harmonics=(8, 9, 6)),  # j = 1 regains at 15.75
             _step(16.5, (0.1, 0.1, -0.3), harmonics=(8, 9, 13)),   # j = 2 loses at 16.125
             _step(17.0, (0.2, -0.1, -0.1), harmonics=(8, 15, 13))]  # j = 1 loses at 16.75
    out = sign_changes(steps)
    assert [(e.bloch, e.kind) for e in out] == [(1, "regains"), (2, "loses"), (1, "loses")]
    assert out[0].d_over_h == pytest.approx(15.75) and out[0].bracket == (15.5, 16.0)
    assert out[0].stable_after and not out[0].first and out[0].harmonic == 7
    assert out[1].d_over_h == pytest.approx(16.125) and out[1].first
    assert not out[1].stable_after and out[1].harmonic == 13      # the negative side's
    assert out[2].d_over_h == pytest.approx(16.75) and not out[2].first
    assert out[2].harmonic == 15 and not out[2].located
    assert out[1].describe(8) == (
        "the 8-fold branch loses stability in Bloch block j = 2 (harmonic 13) between "
        "d/h = 16 and 16.5 (~16.12 by interpolation: not located); the first loss; "
        "unstable after the step at d/h = 16.5")
    assert replace(out[0], located=True).describe(8) == (
        "the 8-fold branch regains stability in Bloch block j = 1 (harmonic 7) at "
        "d/h = 15.75; stable after the step at d/h = 16")
    d = steps[2].to_dict()
    assert d["bloch_min"] == [0.1, 0.1, 0.1] and d["bloch_harmonic"] == [8, 9, 6]
    assert d["stable"] and d["wrinkled"] and d["rotation"] == 1e-9 and d["d_over_h"] == 16.0
    assert d["blocks"][1] == {"j": 1, "lowest": 0.1, "harmonic": 9, "imaginary": 0.0,
                              "rotation": 0.0, "values": [0.1], "mode_tails": None}
    tailed = StepStability(17.0, True, (BlockVerdict(0, (0.2,), 0.2, 8, 0.0, 1e-9,
                                                     (1e-7, 2e-6)),))
    assert StepStability.from_dict(tailed.to_dict()) == tailed      # the tails are kept
    assert not steps[1].stable and steps[1].to_dict()["stable"] is False


def test_no_sign_change_no_event_and_the_record_round_trips():
    steps = (_step(16.0, (0.1, 0.2, 0.3)), _step(17.0, (0.2, 0.1, 0.05)))
    assert sign_changes(steps) == ()
    rec = BranchStability(6, "scipy", steps, (Secondary(16.5, (16.0, 17.0), 1, 7, "loses",
                                                        True, True, True),))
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
