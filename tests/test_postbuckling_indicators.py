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
