"""postbuckling.indicators: the coefficient tails and spectra of a state
with a known Chebyshev x cosine content, and the length the decay asks for."""
import numpy as np
import pytest

from basestates import Problem
from postbuckling.fvk import Discretisation
from postbuckling.indicators import length_for, spectra
from state_helpers import manufactured

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


@pytest.fixture
def disc():
    return Discretisation(FIG2, 7, 24, 12, 6)


def test_the_spectra_are_the_coefficients(disc):
    q = manufactured(disc, 0.5, 0.1)
    sp = spectra(disc, q)
    assert sp.lifted == pytest.approx(0.5 ** np.arange(24), rel=1e-8, abs=1e-14)
    assert sp.flat == pytest.approx(0.5 ** np.arange(12), rel=1e-8, abs=1e-14)
    assert sp.angular == pytest.approx(0.1 ** (np.arange(6) - 1.0), rel=1e-8)


def test_the_tails_are_the_spectra_ends(disc):
    radial, angular = spectra(disc, manufactured(disc, 0.5, 0.1)).tails()
    assert radial == pytest.approx(0.5 ** 10, rel=1e-6)      # the flat patch's row 10 of 12
    assert angular == pytest.approx(0.1 ** 4, rel=1e-6)      # harmonic 5 over harmonic 1


def test_an_axisymmetric_state_has_no_angular_spectrum():
    one = Discretisation(FIG2, 7, 24, 12, 1)
    sp = spectra(one, manufactured(one, 0.5, 0.1))
    assert np.all(sp.angular == 0) and sp.tails()[1] == 0.0


@pytest.mark.parametrize("rho, tol, n", [
    (0.1, 2e-6, 7),          # 10^-k: entry 6 is 1e-6 <= 2e-6 < 1e-5, entry 5
    (0.5, 1e-3, 11),         # 2^-k: 2^-10 = 9.8e-4
    (0.5, 1e-6, 21),
])
def test_the_length_the_decay_asks_for(rho, tol, n):
    spectrum = rho ** np.arange(6.0)
    assert length_for(spectrum, tol) == n
    assert rho ** (n - 1) <= tol < rho ** (n - 2)


def test_the_length_is_never_below_the_present_one():
    assert length_for(0.1 ** np.arange(10.0), 1e-3) == 10


def test_an_envelope_that_does_not_fall_says_nothing():
    assert length_for(np.ones(8), 1e-4) is None
    assert length_for(np.array([1.0, 0.5]), 1e-4) is None          # too short to fit
    # an alternating spectrum (odd entries zero) is read by its envelope: the
    # fit's slope over the last third is 4/5 of the true one, so it asks for a
    # little more than the 21 entries the even ones need
    spectrum = np.where(np.arange(13) % 2 == 0, 0.5 ** np.arange(13.0), 0.0)
    assert 21 <= length_for(spectrum, 0.99 * 2.0 ** -20) <= 24
    assert length_for(np.zeros(8), 1e-4) is None


FRICTION = Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0, slip="complete")


@pytest.fixture(scope="module")
def sliding_state():
    """The axisymmetric state of the sheet with friction at d/h = 8 (n_in = 64)."""
    from postbuckling.axisymmetric import axisymmetric_branch
    disc = Discretisation(FRICTION, 5, 64, 24, 1)
    return disc, axisymmetric_branch(disc, [8.0])[0]


def test_the_energy_balance_is_between_equilibria_solved_on_the_factors_at_the_state(
        sliding_state, monkeypatch):
    """The equilibria at delta -+ h (h = REL delta) start on the LU at the state
    (given as the Jacobian or as its Factors: the same balance) and need no
    Jacobian of their own (Broyden's updates carry them); both ends are
    equilibria: F~ = dE/d delta + D there to the discretisation's error."""
    from pathfollow import Factors
    import postbuckling.newton as pn
    from postbuckling import indicators as ind
    from postbuckling.fvk import jacobian
    from postbuckling.observables import force
    disc, s = sliding_state
    J = jacobian(disc, s.q, s.delta)
    calls, lifts = [], []
    real_jacobian, real_solve = pn.jacobian, ind.solve
    monkeypatch.setattr(pn, "jacobian", lambda *a: calls.append(1) or real_jacobian(*a))
    monkeypatch.setattr(ind, "solve", lambda d, q, delta, **kw: lifts.append(delta)
                        or real_solve(d, q, delta, **kw))
    a = ind.energy_balance(disc, s.q, s.delta, J=J)
    b = ind.energy_balance(disc, s.q, s.delta, J=Factors.of(J))
    assert calls == [] and a == b
    h = ind.REL * s.delta
    assert lifts[:2] == [pytest.approx(s.delta + h, rel=1e-15), pytest.approx(s.delta - h,
                                                                              rel=1e-15)]
    F = force(disc, s.q)
    assert a.gap(F) < 1e-5 and a.dissipation > 0.1 * F


def test_the_energy_balance_extrapolates_away_the_central_differences_h2_term(sliding_state):
    """Richardson from h and h / 3: at h = 3e-2 delta the plain central
    difference between the equilibria is off by ~7e-5 of F~ (its h^2 term;
    measured 2026-12-25), the extrapolated slope and D agree with those at
    h = 1e-2 delta to 1e-7 (what is left is O(h^4) and the states' rounding)."""
    from pathfollow import Factors, tangent
    from postbuckling import indicators as ind
    from postbuckling.fvk import jacobian
    from postbuckling.newton import delta_column, solve
    from postbuckling.observables import energy, force
    from postbuckling.sliding import dissipation
    disc, s = sliding_state
    F = force(disc, s.q)
    near = ind.energy_balance(disc, s.q, s.delta, rel=1e-2)
    far = ind.energy_balance(disc, s.q, s.delta, rel=3e-2)
    assert abs(far.slope - near.slope) < 1e-7 * F
    assert abs(far.dissipation - near.dissipation) < 1e-7 * F
    factors = Factors.of(jacobian(disc, s.q, s.delta))
    t = tangent(factors, delta_column(disc))
    h = 3e-2 * s.delta
    plus, minus = (solve(disc, s.q + g * h * t, s.delta + g * h, factors=factors).q
                   for g in (1.0, -1.0))
    plain = (energy(disc, plus, s.delta + h) - energy(disc, minus, s.delta - h)) / (2 * h)
    assert abs(plain - near.slope) > 3e-5 * F              # what is extrapolated away
    assert abs(dissipation(disc, s.q, (plus - minus) / (2 * h)) - near.dissipation) > 1e-5 * F


def test_the_energy_balance_falls_back_on_a_shorter_step_then_on_the_tangent(
        sliding_state, monkeypatch):
    """Where the equilibria at delta -+ h do not converge, h is cut tenfold,
    then the slope is the tangent's difference (an estimate of the same
    slope: within 1e-5 of F~ here, as between the equilibria)."""
    from postbuckling import indicators as ind
    from postbuckling.newton import NewtonError
    from postbuckling.observables import force
    disc, s = sliding_state
    lifts = []

    def fails(d, q, delta, **kw):
        lifts.append(delta)
        raise NewtonError("no equilibrium here")
    monkeypatch.setattr(ind, "solve", fails)
    b = ind.energy_balance(disc, s.q, s.delta)
    h = ind.REL * s.delta
    assert lifts == [pytest.approx(s.delta + h, rel=1e-15),
                     pytest.approx(s.delta + 0.1 * h, rel=1e-15)]
    F = force(disc, s.q)
    assert b.gap(F) < 1e-5 and b.dissipation > 0.1 * F
    monkeypatch.undo()
    between = ind.energy_balance(disc, s.q, s.delta)
    assert b.slope == pytest.approx(between.slope, rel=1e-5)
    # D answers to the states' rounding through the Airy function (measured
    # 2026-12-21: 25.7860-25.7862 between the equilibria from two paths,
    # 25.7863-25.7865 along their tangents; D / F~ = 0.16)
    assert b.dissipation == pytest.approx(between.dissipation, rel=1e-4)


def test_the_energy_balance_does_not_solve_from_guesses_outside_the_annulus(
        sliding_state, monkeypatch):
    """A tangent that carries R past the edge within h (as near a fold, where
    it grows without bound): no Newton solve from there, the tangent's
    difference instead (finite: no NaN from a patch of negative length)."""
    from postbuckling import indicators as ind
    disc, s = sliding_state
    n = disc.size
    wild = np.zeros(n)
    wild[-disc.n_theta:] = 1e6              # dR/d delta: R beyond A and x0 within h, h / 10
    monkeypatch.setattr(ind, "tangent", lambda factors, g: wild)
    monkeypatch.setattr(ind, "solve", lambda *a, **k: pytest.fail("solved from outside"))
    with np.errstate(all="raise"):
        b = ind.energy_balance(disc, s.q, s.delta)
    assert np.isfinite(b.slope) and np.isfinite(b.dissipation)


def test_an_indicator_at_its_tolerance_passes_and_an_undefined_one_is_not_judged():
    from postbuckling import Settings
    from postbuckling.indicators import Indicators
    t = Settings(energy_tol=1e-4, tail_tol=1e-4)
    assert Indicators(1e-4, 1e-4, 1e-4).failed(t) == []
    assert [f[0] for f in Indicators(2e-4, 1e-4, 3e-4).failed(t)] == ["energy_gap",
                                                                      "angular_tail"]
    assert [f[0] for f in Indicators(None, 2e-4, 0.0).failed(t)] == ["radial_tail"]
