"""postbuckling.continuation, contact, branch, store: the coarse branch (checks 3, 4).

One coarse branch (n_in = 40, n_theta = 4, about 10 s) through the m = 7
bifurcation of the Fig. 2 sheet, frictionless.
"""
import numpy as np
import pytest

from basestates import Problem
from postbuckling import Settings, follow
from postbuckling import store
from postbuckling.axisymmetric import axisymmetric_branch
from postbuckling.continuation import discretisation
from postbuckling.contact import violations
from postbuckling.newton import solve
from postbuckling.observables import energy, force

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
#: coarse for speed, with the tolerances loosened to what it reaches (energy gap
#: 2e-3 .. 5e-3, angular tail up to 7e-2 at d/h = 18): the tests of the path
#: a fixed, collocated coarse grid (the branch's machinery, not its resolution;
#: the measured numbers in the docstrings are of this form)
COARSE = Settings(n_in=40, n_out=16, n_theta=4, energy_tol=1e-2, tail_tol=0.1,
                  dealias=False).fixed()
LIFTS = (14.0, 15.0, 16.0, 16.5, 17.0, 18.0)


@pytest.fixture(scope="module")
def branch():
    return follow(FIG2, 7, LIFTS, COARSE)


def test_branch_leaves_the_axisymmetric_state_at_the_bifurcation(branch):
    assert branch.converged and branch.complete and branch.message == ""
    assert 15.0 < branch.d_w_over_h < 16.0
    assert [s.d_over_h for s in branch.steps] == list(LIFTS)
    for s in branch.steps:
        assert s.wrinkled == (s.d_over_h > branch.d_w_over_h)
        assert s.feasible and s.converged
        if not s.wrinkled:
            assert s.amplitude_over_h == 0 and s.F_tilde == pytest.approx(s.F_axisymmetric,
                                                                            rel=1e-9)
            assert np.ptp(s.R_over_lg) < 1e-9
        else:
            assert s.amplitude_over_h > 0 and np.ptp(s.R_over_lg) > 0.1


def test_supercritical_square_root_law(branch):
    """a ~ (d - d_w)^p with p = 1/2 off the bifurcation, and the onset
    coefficient C describes the first reported steps."""
    assert branch.supercritical is True and branch.pitchfork > 0
    assert branch.amplitude_exponent == pytest.approx(0.5, abs=0.03)     # measured 0.520
    C = branch.amplitude_coefficient
    wr = [s for s in branch.steps if s.wrinkled][:2]
    ratios = [s.amplitude_over_h / np.sqrt(s.d_over_h - branch.d_w_over_h) for s in wr]
    assert np.all(np.abs(np.array(ratios) / C - 1) < 0.15), ratios
    amps = [s.amplitude_over_h for s in branch.steps if s.wrinkled]
    assert np.all(np.diff(amps) > 0)


def test_wrinkled_state_has_lower_energy_and_force(branch):
    """Past d_w the wrinkled state relaxes the hoop compression: lower energy
    and a softer force curve than the (unstable) axisymmetric one."""
    disc1 = discretisation(FIG2, 7, COARSE, 1)
    for s, axi in zip([s for s in branch.steps if s.wrinkled],
                      axisymmetric_branch(disc1, [s.d_over_h for s in branch.steps
                                                  if s.wrinkled])):
        assert s.energy < energy(disc1, axi.q, axi.delta)
        assert s.F_tilde < s.F_axisymmetric


def _slope_gap(b, settings):
    disc = discretisation(FIG2, 7, settings)
    s = b.steps[-1]
    h = 0.01
    E = [energy(disc, solve(disc, s.q, s.d_over_h + e).q, s.d_over_h + e) for e in (-h, h)]
    return abs((E[1] - E[0]) / (2 * h) / s.F_tilde - 1)


def test_energy_slope_is_the_force_on_the_wrinkled_branch(branch):
    """dE/d delta = F on the wrinkled branch, up to the resolution: measured
    gaps 4.2e-3 (n_in = 40), 3.3e-4 (56), 1.6e-4 (64, n_theta = 4), 5.2e-5
    (64, n_theta = 8) at d/h = 17."""
    assert _slope_gap(branch, COARSE) < 1e-2


@pytest.mark.slow
def test_energy_slope_gap_closes_with_resolution(branch):
    fine = COARSE.with_(n_in=64, n_in_max=64)
    gap = _slope_gap(follow(FIG2, 7, (15.0, 16.0, 17.0), fine), fine)
    assert gap < 5e-4 and gap < _slope_gap(branch, COARSE) / 5


def test_contact_conditions_hold_and_fail_when_violated(branch):
    disc = discretisation(FIG2, 7, COARSE)
    s = branch.steps[-1]
    assert violations(disc, s.q, s.d_over_h).ok
    bad = np.array(s.q)
    f = disc.unpack(bad)
    f.W[1:-1] -= 2 * s.d_over_h                    # push the sheet through the plane
    v = violations(disc, disc.pack(f), s.d_over_h)
    assert not v.ok and "touch-down" in v.describe()
    f = disc.unpack(np.array(s.q))
    f.R[:] = FIG2.A + 1
    assert not violations(disc, disc.pack(f), s.d_over_h).ok
    # W - k (R - x)^3 keeps W = W_x = W_xx = 0 on the line and turns the
    # line reaction -W_xxx(R) tensile
    f = disc.unpack(np.array(s.q))
    inner, _ = disc.patches(f.R)
    f.W[:] -= 50 * s.d_over_h * ((f.R - inner.x) / (f.R - FIG2.x0)) ** 3
    v = violations(disc, disc.pack(f), s.d_over_h)
    assert v.min_reaction < 0 and "tensile" in v.describe()


def test_interrupted_branch_resumes_to_the_same_result(branch, tmp_path):
    path = tmp_path / "b.h5"

    class Stop(Exception):
        pass

    def on_step(partial):
        store.write(path, partial)
        if len(partial.steps) == 4:
            raise Stop

    with pytest.raises(Stop):
        follow(FIG2, 7, LIFTS, COARSE, on_step=on_step)
    partial = store.read(path)
    assert len(partial.steps) == 4 and not partial.complete
    done = follow(FIG2, 7, LIFTS, COARSE, resume=partial)
    assert [s.d_over_h for s in done.steps] == list(LIFTS)
    for a, b in zip(done.steps, branch.steps):
        assert a.F_tilde == pytest.approx(b.F_tilde, rel=1e-9)
        assert a.amplitude_over_h == pytest.approx(b.amplitude_over_h, rel=1e-6, abs=1e-12)
    store.write(path, done)
    back = store.read(path)
    assert back.to_dict() == done.to_dict()
    import h5py
    with h5py.File(path) as f:                          # never a NaN in the file
        f.visititems(lambda name, obj: None if not isinstance(obj, h5py.Dataset)
                     or obj.dtype.kind != "f" or np.all(np.isfinite(obj[()]))
                     else pytest.fail(f"NaN in {name}"))
        assert all(np.all(np.isfinite(v)) for v in f.attrs.values()
                   if isinstance(v, (float, np.floating)))
    with pytest.raises(ValueError, match="resume"):
        follow(FIG2, 8, LIFTS, COARSE, resume=back)


def test_lift_off_returns_the_steps_done_and_says_why():
    small = FIG2.with_(A=10.0)
    b = follow(small, 7, (10.0, 35.0, 60.0), COARSE)
    assert not b.complete and not b.converged
    assert [s.d_over_h for s in b.steps] == [10.0] and "edge" in b.message


def test_dense_lifts_near_d_w_do_not_throttle_the_path():
    b = follow(FIG2, 7, (15.5, 15.51, 20.0), COARSE)
    assert b.complete and [s.d_over_h for s in b.steps] == [15.5, 15.51, 20.0]
    assert len(b.path) < 40


def test_no_bifurcation_in_range_gives_an_axisymmetric_branch():
    b = follow(FIG2, 7, (8.0, 10.0), COARSE)
    assert b.d_w_over_h is None and b.supercritical is None and b.converged
    assert all(not s.wrinkled for s in b.steps)
    assert force(discretisation(FIG2, 7, COARSE), b.steps[0].q) == \
        pytest.approx(b.steps[0].F_tilde)


def test_amplitude_is_the_fourier_coefficient_of_w_on_the_circle(branch):
    """The reported amplitude against an independent measure: W sampled at 256
    equally spaced angles round the whole disk on r = circle <R>, its cos(m theta)
    coefficient by the FFT (exact for the represented harmonics), and max - min
    from the same samples; the sampler itself reproduces the collocation values."""
    from postbuckling.observables import sample
    disc = discretisation(FIG2, 7, COARSE)
    for s in [s for s in branch.steps if s.wrinkled]:
        f = disc.unpack(s.q)
        inner, _ = disc.patches(f.R)
        assert np.allclose(sample(disc, s.q, inner.x, disc.basis.points[None, :]), f.W,
                           rtol=0, atol=1e-10 * np.abs(f.W).max())
        theta = 2 * np.pi * np.arange(256) / 256
        r = COARSE.circle * float(np.mean(f.R))
        w = sample(disc, s.q, np.full(256, r), theta)
        c = np.fft.rfft(w) / 128
        assert abs(c[7]) == pytest.approx(s.amplitude_over_h, rel=1e-6)
        assert np.all(np.abs(c[1:7]) < 1e-8 * abs(c[7]))   # m-fold: no harmonic below m
        dense = sample(disc, s.q, np.full(2048, r), np.linspace(0, 2 * np.pi, 2048))
        assert np.ptp(dense) == pytest.approx(s.peak_to_peak_over_h, rel=1e-4)


def test_a_coarse_branch_is_not_called_converged_at_the_default_tolerances(branch):
    """The same states judged by the default tolerances (1e-4): every step
    fails the energy identity (n_in = 40), the wrinkled ones the angular tail
    too, and each failure names its remedy."""
    strict = follow(FIG2, 7, LIFTS, COARSE.with_(energy_tol=1e-4, tail_tol=1e-4),
                    resume=None)
    assert strict.complete and not strict.converged
    bad = dict(strict.unresolved())
    assert sorted(bad) == list(LIFTS)
    for s in strict.steps:
        names = {name for name, *_ in bad[s.d_over_h]}
        assert "energy_gap" in names
        assert ("angular_tail" in names) == s.wrinkled
        assert not s.converged
    remedies = {r for f in bad.values() for *_, r in f}
    assert remedies == {"raise --n-theta and --n-in", "raise --n-theta"}


def test_energy_identity_falls_with_the_radial_resolution():
    """F~ = dE/d delta on the axisymmetric state at d/h = 12 (the tangent
    difference of postbuckling.indicators): the gap falls from ~2e-3 at
    n_in = 40 to ~5e-6 at n_in = 64."""
    from postbuckling.indicators import indicators
    gaps = []
    for n in (40, 48, 56, 64):
        one = discretisation(FIG2, 7, Settings(n_in=n), 1)
        s = axisymmetric_branch(one, [12.0])[0]
        gaps.append(indicators(one, s.q, 12.0, force(one, s.q)).energy_gap)
    assert all(b < a for a, b in zip(gaps, gaps[1:])), gaps
    assert gaps[0] > 1e-3 and gaps[-1] < 2e-5


def test_energy_identity_is_a_property_of_the_state_not_of_its_path():
    """The same state reached along three continuation paths: the states
    differ by ~5e-11 (the rounding floor of the discrete problem), and the
    energy identity, between the equilibria at delta -+ h, by 2e-4 of
    itself (measured 2026-12-21: 4.9693e-6, 4.9696e-6, 4.9704e-6).  Along
    the tangent (until then) it answered to the states' rounding by +-6 %
    (5.2e-6, 4.9e-6, 4.7e-6): the tangent's error along the Jacobian's
    near-null Airy mode (docs/postbuckling.md section 5)."""
    from postbuckling.indicators import indicators
    one = discretisation(FIG2, 7, Settings(), 1)
    gaps = []
    for targets in ([12.29], [6.0, 12.29], [0.3, 1.0, 3.0, 12.29]):
        s = axisymmetric_branch(one, targets)[-1]
        gaps.append(indicators(one, s.q, 12.29, force(one, s.q)).energy_gap)
    assert max(gaps) - min(gaps) < 0.01 * min(gaps), gaps
    assert 1e-6 < min(gaps) < 1e-5, gaps          # the discretisation error, not noise
