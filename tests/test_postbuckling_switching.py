"""postbuckling.switching: the m-fold state on the m/2 sector, the period
doubling located there against the Bloch block j = m/2 (another assembly,
another grid), and the branch it starts."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from basestates import Problem
from postbuckling import Settings, follow, store
from postbuckling.fvk import Discretisation
from postbuckling.newton import solve
from postbuckling.observables import energy
from postbuckling.refine import transfer
from postbuckling.secondary import Secondary
from postbuckling.sector import sector_spectrum
from postbuckling.spectra import verdicts
from postbuckling.switching import follow_secondary, half_sector, with_stability

#: the smaller sheet of docs/postbuckling.md section 7: its 6-fold branch
#: loses stability to block j = 3 (harmonic 3) near d/h = 16.7
P20 = Problem(nu=0.47, x0=0.32, A=20.0, tau=0.0)
COARSE = Settings(n_in=48, n_out=16, n_theta=6, dealias=False).fixed()
BRACKET = (16.4, 16.9)


@pytest.fixture(scope="module")
def six_fold():
    b = follow(P20, 6, list(BRACKET), COARSE)
    assert b.complete and all(s.wrinkled for s in b.steps)
    return b


@pytest.fixture(scope="module")
def doubled(six_fold):
    event = Secondary(16.7, BRACKET, 3, 3, "loses", False, True)
    return follow_secondary(six_fold, event, [BRACKET[1]])


def test_the_half_sector_holds_the_m_fold_state_exactly(six_fold):
    """An m-fold state is m/2-fold: on the 3-fold sector (twice the points:
    the 6-fold sector's and their mirror images about pi/6) it has the same
    energy, and it is a solution there, turned by pi/m or not: Newton from
    it moves no unknown by more than 1e-9 of its field's size (the
    derivatives at the shared points agree to rounding, 1e-11)."""
    s = six_fold.steps[0]
    disc = six_fold.grid(s)
    half = half_sector(disc)
    assert (half.m, half.n_theta, half.n_in) == (3, 12, 48)
    for turn in (False, True):
        q = transfer(disc, s.q, half, rotate=turn)
        assert energy(half, q, s.d_over_h) == pytest.approx(s.energy, rel=1e-12)
        moved = half.unpack(solve(half, q, s.d_over_h).q - q)
        for name in ("W", "phi_in", "phi_out", "R"):
            size = np.abs(getattr(half.unpack(q), name)).max()
            assert np.abs(getattr(moved, name)).max() < 1e-9 * size, name
    with pytest.raises(ValueError, match="divisor"):
        transfer(disc, s.q, Discretisation(P20, 4, 48, 16, 8, False))
    with pytest.raises(ValueError, match="even number of folds"):
        half_sector(Discretisation(P20, 7, 48, 16, 6, False))


def test_the_half_sector_pencil_holds_bloch_block_m_over_2(six_fold):
    """The 3-fold sector's odd harmonics are block 3's modes even about
    theta = 0 (unturned) or about pi/6 (turned): the lowest eigenvalue of
    each is one of block 3's (bloch.py's whole-period assembly in dual
    numbers against fvk.py's sector Jacobian)."""
    s = six_fold.steps[0]
    disc = six_fold.grid(s)
    block = verdicts(disc, s.q, s.d_over_h, k=6, blocks=(3,))[0]
    found = []
    for turn in (False, True):
        sp = sector_spectrum(half_sector(disc), transfer(disc, s.q, half_sector(disc),
                                                         rotate=turn), s.d_over_h)
        assert sp.harmonic % 6 == 3                                     # an odd harmonic
        assert np.abs(np.array(block.values) - sp.lowest).min() < 1e-6 * abs(sp.lowest) + 1e-9
        found.append(sp.lowest)
    assert found[0] == pytest.approx(block.lowest, rel=1e-6)          # the critical one
    assert found[1] > found[0] + 0.01


def test_the_period_doubling_is_located_where_block_3_vanishes(six_fold, doubled):
    disc = six_fold.grid(six_fold.steps[0])
    a, b = (s.q for s in six_fold.steps)
    w = (doubled.d_over_h - BRACKET[0]) / (BRACKET[1] - BRACKET[0])
    q = solve(disc, a + w * (b - a), doubled.d_over_h).q
    at = verdicts(disc, q, doubled.d_over_h, blocks=(3,))[0].lowest
    ends = [verdicts(disc, s.q, s.d_over_h, blocks=(3,))[0].lowest for s in six_fold.steps]
    assert ends[0] > 0 > ends[1]
    assert abs(at) < 1e-5 * min(abs(e) for e in ends)
    assert BRACKET[0] < doubled.d_over_h < BRACKET[1]
    assert (doubled.symmetry, doubled.harmonic, doubled.rotate) == (3, 3, False)


def test_the_doubled_branch_is_supercritical_stable_and_lower_in_energy(six_fold, doubled):
    """Born supercritically (kappa > 0) from the branch that lost
    stability: at d/h = 16.9 its state has every other fold larger
    (harmonic 3 of the amplitude), a lower energy than the 6-fold state at
    the same lift, and is stable in its sector."""
    assert doubled.supercritical and doubled.pitchfork > 0
    assert doubled.complete and doubled.message == ""
    (s,) = doubled.steps
    parent = six_fold.steps[1]
    assert s.d_over_h == parent.d_over_h
    assert s.amplitude_over_h > 0.1 and s.wrinkled
    assert s.energy < parent.energy
    assert s.stable and s.sector_lowest > 0
    d = doubled.to_dict()
    assert d["symmetry"] == 3 and len(d["steps"]) == 1 and d["grid"] == [48, 16, 12]


def test_the_m_over_2_fold_bloch_blocks_are_the_m_fold_blocks_merged(six_fold):
    """The 6-fold state is 3-fold: on the 3-fold grid (the same period
    points, twice the harmonics a period) its Bloch block 0 (harmonics 3k)
    holds the 6-fold blocks 0 and 3 (6k, 6k + 3), and block 1 (3k + 1)
    the 6-fold blocks 1 (6k + 1) and 4 (6k + 4, the mirror of block 2):
    each 3-fold block's lowest eigenvalue is the lower of its two 6-fold
    ones, a whole-period assembly on another period against itself."""
    s = six_fold.steps[0]
    disc = six_fold.grid(s)
    half = half_sector(disc)
    six = {b.j: b for b in verdicts(disc, s.q, s.d_over_h)}
    three = {b.j: b for b in verdicts(half, transfer(disc, s.q, half), s.d_over_h)}
    assert sorted(six) == [0, 1, 2, 3] and sorted(three) == [0, 1]
    for j, (a, b) in {0: (0, 3), 1: (1, 2)}.items():
        low = min(six[a].lowest, six[b].lowest)
        assert three[j].lowest == pytest.approx(low, rel=1e-6, abs=1e-9), j
        assert three[j].harmonic % 3 in {j, -j % 3}          # |3k + j|


def test_the_doubled_branch_against_its_own_bloch_blocks(doubled):
    """with_stability: the 3-fold state's blocks j = 0, 1 at every step
    (every angular perturbation of the disk); block 0 holds the 3-fold
    sector pencil's eigenvalues (its modes even about theta = 0, another
    assembly on another grid), and the verdict is stored and printed."""
    sb = with_stability(doubled)
    (s,), (st,) = sb.steps, sb.bloch.steps
    assert st.d_over_h == s.d_over_h and [b.j for b in st.blocks] == [0, 1]
    sector = sector_spectrum(sb.grid, s.q, s.d_over_h)
    block0 = np.real(np.array(st.blocks[0].values))
    for v in sector.values[:3]:
        assert np.abs(block0 - v).min() < 1e-6 * abs(v) + 1e-9
    assert st.stable == all(b.lowest > 0 for b in st.blocks)
    d = sb.to_dict()
    assert d["bloch"]["steps"][0]["bloch_min"] == [b.lowest for b in st.blocks]
    assert doubled.bloch is None and "bloch" not in doubled.to_dict()


@pytest.mark.parametrize("event, message", [
    (Secondary(16.7, BRACKET, 1, 5, "loses", False, True), "j = 1 needs the whole disk"),
    (Secondary(16.7, BRACKET, 3, 3, "regains", True, False), "regains stability"),
])
def test_what_is_not_period_doubling_is_refused_by_name(six_fold, event, message):
    with pytest.raises(ValueError, match=message):
        follow_secondary(six_fold, event, [16.9])
    with pytest.raises(TypeError, match="Secondary"):
        follow_secondary(six_fold, (16.7, BRACKET), [16.9])


@settings(max_examples=60, deadline=None)
@given(n=st.one_of(st.integers(-5, 40), st.floats(allow_nan=True), st.booleans(), st.none()))
def test_the_half_sectors_angular_points_are_checked_by_name(n):
    """Any n_theta: None or an integer >= 2 n_theta of the parent gives the
    m/2 sector's grid; anything else is refused naming n_theta and the
    least it may be."""
    disc = Discretisation(P20, 6, 48, 16, 6, False)
    ok = n is None or (not isinstance(n, bool) and float(n).is_integer() and n >= 12)
    if ok:
        half = half_sector(disc, n)
        assert half.m == 3 and half.n_theta == (12 if n is None else int(n))
    else:
        with pytest.raises(ValueError, match=r"n_theta = .*at least twice.*\(12\)"):
            half_sector(disc, n)


def test_a_resumed_secondary_branch_is_the_uninterrupted_one(six_fold, tmp_path):
    """on_step hands over the branch after every step; stored
    (store.write_secondary) and given back as ``resume``, the path goes on
    from its last two points without locating again and lands on the same
    states as the run that was never stopped."""
    event = Secondary(16.7, BRACKET, 3, 3, "loses", False, True)
    seen = []
    whole = follow_secondary(six_fold, event, [16.8, 16.9], on_step=seen.append)
    assert [len(p.steps) for p in seen] == [1, 2] and not seen[0].complete
    assert whole.complete and len(whole.path) >= 3
    store.write_secondary(tmp_path / "part.h5", seen[0])
    part = store.read_secondary(tmp_path / "part.h5")
    assert part.d_over_h == whole.d_over_h and part.harmonic == whole.harmonic == 3
    assert part.grid == whole.grid and part.settings == six_fold.settings
    assert np.array_equal(part.mode, whole.mode) and len(part.path) == len(seen[0].path)
    with_bloch = with_stability(whole)
    store.write_secondary(tmp_path / "whole.h5", with_bloch)
    back = store.read_secondary(tmp_path / "whole.h5")
    assert back.to_dict() == with_bloch.to_dict()
    resumed = follow_secondary(six_fold, event, [16.8, 16.9], resume=part)
    assert resumed.complete and [s.d_over_h for s in resumed.steps] == [16.8, 16.9]
    for a, b in zip(whole.steps, resumed.steps):
        assert np.abs(a.q - b.q).max() <= 1e-10 * np.abs(a.q).max()
    as_branch = store.read_states(tmp_path / "whole.h5")
    assert as_branch.m == 3 and as_branch.grid(as_branch.steps[0]) == whole.grid
    assert store.read_states(tmp_path / "part.h5").d_w_over_h is None
    with pytest.raises(ValueError, match="resume: the stored branch .* d-range"):
        follow_secondary(six_fold, event, [16.85, 16.9], resume=part)
    with pytest.raises(ValueError, match="resume: the stored branch keeps the mirror line"):
        follow_secondary(six_fold, event, [16.8, 16.9], resume=part, rotate=not part.rotate)
    with pytest.raises(TypeError, match="SecondaryBranch"):
        follow_secondary(six_fold, event, [16.8, 16.9], resume=six_fold)


def test_the_secondary_branch_adapts_its_angular_grid_up_to_twice_the_parents(six_fold,
                                                                             tmp_path):
    """With parent settings that allow n_theta up to 8, the 3-fold sector may
    grow to 16 (the same resolution over twice the angle): its unresolved
    coarse state (angular tail ~7e-2 on 12 points) is reported on a finer
    grid, with a smaller tail; the steps keep their own grids through the
    store, with_stability and a resume."""
    from dataclasses import replace
    from postbuckling.indicators import spectra
    from postbuckling.switching import largest_n_theta
    parent = replace(six_fold, settings=COARSE.with_(n_theta_max=8))
    event = Secondary(16.7, BRACKET, 3, 3, "loses", False, True)
    seen = []
    sb = follow_secondary(parent, event, [16.8, 16.9], on_step=seen.append)
    assert largest_n_theta(parent, sb.grid) == 16 and sb.grid.n_theta == 12
    grids = [(s.n_in, s.n_out, s.n_theta) for s in sb.steps]
    assert all(g[:2] == (48, 16) and 12 < g[2] <= 16 for g in grids), grids
    fixed = follow_secondary(six_fold, event, [16.9])
    assert sb.steps[-1].angular_tail < 0.5 * fixed.steps[-1].angular_tail
    stored = store.read_states(_written(tmp_path / "sb.h5", sb))
    for s in stored.steps:
        disc = stored.grid(s)
        assert disc.n_theta == s.n_theta and disc.size == s.q.size
        assert spectra(disc, s.q).tails()[1] == pytest.approx(s.angular_tail, rel=1e-9)
    own = with_stability(sb)
    assert [x.d_over_h for x in own.bloch.steps] == [16.8, 16.9]
    part = store.read_secondary(_written(tmp_path / "part.h5", seen[0]))
    resumed = follow_secondary(parent, event, [16.8, 16.9], resume=part)
    assert [(s.n_in, s.n_out, s.n_theta) for s in resumed.steps] == grids
    assert resumed.steps[-1].F_tilde == pytest.approx(sb.steps[-1].F_tilde, rel=1e-9)


def _written(path, sb):
    store.write_secondary(path, sb)
    return path
