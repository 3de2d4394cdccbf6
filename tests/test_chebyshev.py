"""The Chebyshev core (basestates.chebyshev)."""
import numpy as np
import pytest
from numpy.polynomial import chebyshev as C

from basestates import chebyshev as cheb


def test_nodes_ascending_and_end_points():
    s = cheb.nodes(9)
    assert s[0] == -1.0 and s[-1] == 1.0 and np.all(np.diff(s) > 0)


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_diff_exact_for_polynomials(k):
    n = 12
    s = cheb.nodes(n)
    c = np.arange(1.0, n + 1.0) / n          # a degree n-1 polynomial
    exact = C.chebval(s, C.chebder(c, k))
    assert np.allclose(cheb.diff(n, k) @ C.chebval(s, c), exact, rtol=0, atol=1e-9 * np.abs(exact).max())


def test_diff_converges_spectrally():
    errs = []
    for n in (8, 16, 24, 32):
        s = cheb.nodes(n)
        f = np.exp(np.sin(2 * s))
        errs.append(np.abs(cheb.diff(n, 1) @ f - 2 * np.cos(2 * s) * f).max())
    assert errs[1] < 1e-3 * errs[0] and errs[3] < 1e-10


def test_barycentric_interpolation_and_nodes():
    # poles at +-i/2: error ~ rho^-n with rho = (1 + sqrt 5) / 2, ~1e-8 at n = 40
    n = 40
    s = cheb.nodes(n)
    f = 1.0 / (1.0 + 4 * s ** 2)
    t = np.linspace(-1, 1, 41)
    assert np.abs(cheb.interp(n, t) @ f - 1.0 / (1.0 + 4 * t ** 2)).max() < 1e-6
    assert np.allclose(cheb.interp(n, s[[0, 7]]) @ f, f[[0, 7]], rtol=0, atol=0)


def test_clenshaw_curtis():
    w = cheb.quad_weights(17)
    s = cheb.nodes(17)
    assert abs(w.sum() - 2.0) < 1e-14
    assert abs(w @ s ** 16 - 2.0 / 17) < 1e-14          # exact for degree 16
    assert abs(cheb.quad_weights(40) @ np.exp(cheb.nodes(40)) - (np.e - 1 / np.e)) < 1e-14


def test_resample_to_first_kind():
    n, m = 20, 17
    s = cheb.nodes(n)
    assert np.allclose(cheb.resample(n, m) @ s ** 5, cheb.first_kind(m) ** 5, atol=1e-13)


def test_tail_flags_unresolved():
    s = cheb.nodes(24)          # cos: |c_k| = 2 J_k(1), below rounding past k ~ 18
    assert cheb.tail(np.cos(s)) < 1e-13
    assert cheb.tail(np.abs(s)) > 1e-3


def test_too_few_nodes():
    with pytest.raises(ValueError, match="at least 2"):
        cheb.nodes(1)
