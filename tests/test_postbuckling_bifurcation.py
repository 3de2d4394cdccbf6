"""postbuckling.bifurcation against the linear toolkit (check 2 of the issue).

The nonlinear 2-D code and the m-mode operator of stability are independent
discretisations of one linearisation: the zero of the harmonic-m Jacobian on
the axisymmetric branch must sit at stability's d_w(m), with the same mode.
"""
import numpy as np
import pytest

from basestates import Problem, chebyshev
from stability import Settings as StabilitySettings, find_threshold
from postbuckling.bifurcation import locate
from postbuckling.fvk import Discretisation

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


@pytest.fixture(scope="module")
def linear():
    return find_threshold(FIG2, StabilitySettings(table=True))


@pytest.mark.parametrize("m", [6, 7, 8])
def test_bifurcation_is_the_linear_threshold(m, linear):
    d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}[m]
    b = locate(Discretisation(FIG2, m, 56, 16, 2), (0.95 * d_w, 1.05 * d_w))
    # measured |d_b / d_w - 1| = 5-7e-4 at n_in = 48, 1.0e-5 at 64 (README)
    assert abs(b.delta / d_w - 1) < 1e-3


def test_bifurcating_mode_is_the_linear_eigenfunction(linear):
    m = linear.m
    b = locate(Discretisation(FIG2, m, 56, 16, 2), (0.95 * linear.d_w_over_h,
                                                     1.05 * linear.d_w_over_h))
    e = linear.eigenpair
    f_lin = e.f / e.f[np.argmax(np.abs(e.f))]
    x, f = b.deflection_mode()
    s = 2 * (np.asarray(e.x) - x[0]) / (x[-1] - x[0]) - 1
    f_nl = np.polynomial.chebyshev.chebval(np.clip(s, -1, 1), chebyshev.coefficients(f))
    f_nl = f_nl / f_nl[np.argmax(np.abs(f_nl))]
    # measured max |f_nl - f_lin| = 1.8e-3, 2.7e-4, 3.4e-5 at n_in = 48, 56, 64
    assert np.abs(f_nl - f_lin).max() < 2e-3


@pytest.mark.parametrize("m, bracket", [(12, (14.8937, 20.0)), (13, (14.8937, 21.0))])
def test_wide_brackets_as_follow_builds_them(m, bracket, linear):
    """The bordered test function has poles over a wide bracket: the
    det-sign bisection comes first (a frozen border once gave d_w(13) 6 % low)."""
    d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}[m]
    b = locate(Discretisation(FIG2, m, 48, 24, 2), bracket)
    assert abs(b.delta / d_w - 1) < 2e-3                # measured 6.7e-4, 7e-4


def test_no_bifurcation_outside_the_bracket_is_refused():
    with pytest.raises(ValueError, match="no bifurcation of m = 7"):
        locate(Discretisation(FIG2, 7, 32, 12, 2), (8.0, 10.0))
