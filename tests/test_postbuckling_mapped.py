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


@pytest.mark.parametrize("inner", [0.0, 0.1])
@pytest.mark.parametrize("m", [2, 3])
def test_bracket_and_biharmonic_of_harmonic_polynomials(m, inner):
    """A manufactured check of every term of the polar bracket (the twist term
    -2 (a_xt/x - a_t/x^2)(b_xt/x - b_t/x^2) included) and of the biharmonic on
    a patch whose outer curve depends on theta (the mapping's beta != 0),
    against Cartesian results: for a = Re f(z), b = Re g(z),
    [a, b] = a_XX b_YY + a_YY b_XX - 2 a_XY b_XY = -2 Re(f'' conj(g'')).
    With f = z^m, g = z^(2m):
        [a, b] = -4 m^2 (m - 1)(2m - 1) x^(3m-4) cos(m theta),
        [a, a] = -2 m^2 (m - 1)^2 x^(2m-4),
    and grad^4 (x^(m+4) cos(m theta)) = (8m + 16)(4m + 4) x^m cos(m theta).
    ``inner``: the inner curve's waviness (both terms of the mapping's beta)."""
    b = Sector(m, 10)
    p = Patch(16, b, 0.5 + inner * np.cos(m * b.points), 3 + 0.3 * np.cos(m * b.points))
    x, th = p.x, b.points[None, :]
    a = x ** m * np.cos(m * th)
    g = x ** (2 * m) * np.cos(2 * m * th)
    da, dg = p.derivatives(a), p.derivatives(g)
    ab = -4 * m ** 2 * (m - 1) * (2 * m - 1) * x ** (3 * m - 4) * np.cos(m * th)
    aa = -2 * m ** 2 * (m - 1) ** 2 * x ** (2 * m - 4) + 0 * th
    assert np.max(np.abs(p.bracket(da, dg, a) - ab)) < 1e-8 * np.abs(ab).max()
    assert np.max(np.abs(p.bracket(da, da, a) - aa)) < 1e-8 * np.abs(aa).max()
    u = x ** (m + 4) * np.cos(m * th)
    bh = (8 * m + 16) * (4 * m + 4) * x ** m * np.cos(m * th)
    assert np.max(np.abs(p.biharmonic(u) - bh)) < 1e-7 * np.abs(bh).max()
