"""postbuckling.angular and postbuckling.mapped: exact derivatives on a wavy patch."""
import numpy as np
import pytest

from postbuckling.angular import Sector
from postbuckling.mapped import Patch


@pytest.mark.parametrize("m", [2, 7])
def test_sector_derivatives_are_exact_on_the_harmonics(m):
    b = Sector(m, 6)
    th = b.points
    for k in range(6):
        assert np.allclose(b.d_even @ np.cos(k * m * th), -k * m * np.sin(k * m * th),
                           atol=1e-10 * (1 + k * m))
    for k in range(1, 7):
        assert np.allclose(b.d_odd @ np.sin(k * m * th), k * m * np.cos(k * m * th),
                           atol=1e-10 * (1 + k * m))
    c = np.array([1.0, 0.3, -0.2, 0, 0, 0.01])
    assert np.allclose(b.to_coefficients @ (np.cos(np.outer(th, m * np.arange(6))) @ c), c)
    assert b.mean(np.cos(m * th)) == pytest.approx(0, abs=1e-14)
    assert b.harmonic(np.cos(m * th)) == pytest.approx(1)


def test_sector_refuses_bad_symmetry():
    with pytest.raises(ValueError, match="m = 1"):
        Sector(1, 4)
    with pytest.raises(ValueError, match="n_theta"):
        Sector(7, 0)


def _wavy_patch(m=3, n=14, t=7):
    b = Sector(m, t)
    R = 5 + 0.4 * np.cos(m * b.points)           # x^3 cos(m theta): harmonics <= 4 < t
    return Patch(n, b, np.full(t, 0.5), R), b


def test_polar_derivatives_on_a_wavy_patch():
    """u = x^3 cos(m theta) is a polynomial of degree 3 in s at each theta and a
    trigonometric polynomial of degree 3 (in m theta) at each s: its mapped
    derivatives, Laplacian and bracket are exact to rounding."""
    m = 3
    p, b = _wavy_patch(m)
    x, th = p.x, b.points[None, :]
    u = x ** 3 * np.cos(m * th)
    assert np.allclose(p.dx(u), 3 * x ** 2 * np.cos(m * th), rtol=1e-9, atol=1e-9)
    assert np.allclose(p.dtheta(u), -m * x ** 3 * np.sin(m * th), rtol=1e-9, atol=1e-8)
    lap = (9 - m ** 2) * x * np.cos(m * th)
    assert np.allclose(p.laplacian(u), lap, rtol=1e-8, atol=1e-7)
    # [x^2, u] = 2 (u_r / r + u_tt / r^2) + 2 u_rr
    v = x ** 2 + 0 * th
    br = p.bracket(p.derivatives(v), p.derivatives(u), u)
    assert np.allclose(br, 2 * lap, rtol=1e-8, atol=1e-6)


def test_operators_act_on_batches_as_on_single_fields():
    p, b = _wavy_patch()
    rng = np.random.default_rng(0)
    u = rng.normal(size=(p.n, b.n, 3))
    for j in range(3):
        assert np.allclose(p.biharmonic(u)[..., j], p.biharmonic(u[..., j]))
