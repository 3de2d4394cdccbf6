"""postbuckling.dual, angular.Period, bloch: the linearisation in Bloch waves.

Independent checks: the forward-mode arithmetic against finite differences;
block 0 on even perturbations against the sector Jacobian (analytic fields,
complex step in R: another code path); the Bloch shift d/dtheta + i j
against plain periodic differentiation on a longer period (a 4-fold state
seen as 2-fold); at an axisymmetric state every block's eigenvalues against
the linear toolkit's coupled operator of each harmonic.
"""
import numpy as np
import pytest
import scipy.linalg as sla

import basestates
from basestates import Problem
from postbuckling.angular import Period
from postbuckling.axisymmetric import axisymmetric_branch, spread
from postbuckling.bloch import block, on_period, wave_jacobian
from postbuckling.dual import Dual, Pair, act, stack
from postbuckling.fvk import Discretisation, Fields, jacobian, residual
from postbuckling.spectra import spectrum
from stability import eigen
from stability.operator import (Blocks, _bilaplacian, _bracket, _clamped_basis, _end_rows,
                                _null, _phi_inner_rows, _power_derivs, _span_rows, assemble,
                                discretise, reduce)

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


# --- the arithmetic ---------------------------------------------------------------

def _fd(fn, x, dx, e=1e-7):
    return (fn(x + e * dx) - fn(x - e * dx)) / (2 * e)


@pytest.mark.parametrize("name, fn", [
    ("product", lambda u, v: u * v), ("quotient", lambda u, v: u / v),
    ("reciprocal", lambda u, v: 2.0 / v), ("power", lambda u, v: v ** 3 - u ** 2),
    ("difference", lambda u, v: 1.0 - u - v * 2.0 + (u - 3.0)),
    ("mixed", lambda u, v: (u * v - v) / (u ** 2 + 1.0) + np.full(v.shape, 2.0) * u),
])
def test_dual_arithmetic_is_the_derivative(name, fn):
    rng = np.random.default_rng(1)
    u, v = rng.normal(size=(3, 4)), 2 + rng.random((3, 4))
    du, dv = rng.normal(size=(3, 4, 2)), rng.normal(size=(3, 4, 2))
    out = fn(Dual(u, du), Dual(v, dv))
    assert np.allclose(out.b, fn(u, v))
    for k in range(2):
        expect = (fn(u + 1e-7 * du[..., k], v + 1e-7 * dv[..., k])
                  - fn(u - 1e-7 * du[..., k], v - 1e-7 * dv[..., k])) / 2e-7
        assert np.allclose(out.t[..., k], expect, rtol=1e-6, atol=1e-7), name


def test_dual_indexing_reshape_stack_and_pair():
    rng = np.random.default_rng(2)
    x = Dual(rng.normal(size=(3, 4)), rng.normal(size=(3, 4, 5)))
    assert np.array_equal(x[0].t, x.t[0]) and np.array_equal(x[:, None].b, x.b[:, None])
    r = x.reshape(12)
    assert r.t.shape == (12, 5) and np.array_equal(r.t[5], x.t[1, 1])
    s = stack([x[0], x.b[1]])            # a plain array has no changes
    assert np.array_equal(s.t[1], np.zeros((4, 5))) and np.array_equal(s.b[1], x.b[1])
    A, B = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
    y = act(Pair(A, B), x, lambda M, u: np.tensordot(M, u, axes=(1, 0)))
    assert np.allclose(y.b, A @ x.b) and np.allclose(y.t[..., 2], B @ x.t[..., 2])
    with pytest.raises(ValueError, match="integer powers"):
        x ** 0.5
    assert np.allclose((np.ones(4) + x).b, 1 + x.b)      # an ndarray defers to Dual
    assert np.allclose(x.reshape((4, 3)).t[3, 2], x.t.reshape(4, 3, 5)[3, 2])
    plain = act(Pair(A, B), x.b, lambda M, u: M @ u)      # a plain array: the base map
    assert np.allclose(plain, A @ x.b)
    assert np.array_equal(stack([x.b, x.b]), np.stack([x.b, x.b]))


# --- the period basis ---------------------------------------------------------------

def test_period_differentiates_a_bloch_wave_exactly():
    P = Period(7, 12, 2)
    th = P.points
    u = np.exp(23j * th) + 0.5 * np.exp(-12j * th)           # harmonics 3 m + 2, -2 m + 2
    du = 23j * np.exp(23j * th) - 6j * np.exp(-12j * th)
    v = u * np.exp(-2j * th)
    assert np.abs(P.d @ v - du * np.exp(-2j * th)).max() < 1e-12
    assert sorted(P.wavenumbers) == sorted(abs(7 * k + 2) for k in range(-6, 6))
    P0 = Period(7, 12)
    assert P0.d.dtype == float
    f = np.cos(14 * P0.points) + np.sin(7 * P0.points)
    assert np.abs(P0.d @ f + 14 * np.sin(14 * P0.points) - 7 * np.cos(7 * P0.points)).max() < 1e-12


@pytest.mark.parametrize("args, match", [((1, 4), "m = 1"), ((7, 5), "n = 5"),
                                         ((7, 4, 7), "j = 7"), ((7, 4, -1), "j = -1")])
def test_period_refuses_bad_arguments_by_name(args, match):
    with pytest.raises(ValueError, match=match):
        Period(*args)


# --- block 0 is the sector problem on even perturbations ------------------------------

def _state(disc, rng):
    """A mirror-symmetric m-fold point (not a solution: the Jacobian is
    defined everywhere)."""
    q = rng.normal(size=disc.size) * 0.1
    phi = disc.basis.phi
    q[-disc.n_theta:] = 8 + 0.3 * np.cos(phi) + 0.1 * np.cos(2 * phi)
    return q


@pytest.mark.parametrize("tau", [0.0, 1.0])
def test_block_zero_on_even_perturbations_is_the_sector_jacobian(tau):
    """With friction the line's jumps (postbuckling.friction) enter the
    block through the dual arithmetic, the sector's R columns by complex step."""
    disc = Discretisation(FIG2.with_(tau=tau), 7, 14, 10, 3)
    q = _state(disc, np.random.default_rng(3))
    wd, J, res = wave_jacobian(disc, q, 3.0, 0)
    t, N = disc.n_theta, wd.n_theta
    A = np.cos(np.outer(Period(7, N).phi, np.arange(t))) @ disc.basis.to_coefficients

    def even(v):
        f = disc.unpack(v)
        return wd.pack(Fields(f.W @ A.T, f.phi_in @ A.T, f.phi_out @ A.T, A @ f.R))

    rng = np.random.default_rng(4)
    V = rng.normal(size=(disc.size, 5))
    got = J @ np.stack([even(v) for v in V.T], axis=1)
    want = jacobian(disc, q, 3.0) @ V
    r_sector = residual(disc, q, 3.0)
    a = s = 0
    for count, space in disc.row_spaces:
        g = got[a:a + count * N].reshape(count, N, -1)
        w = want[s:s + count * t].reshape(count, t, -1)
        rb = res[a:a + count * N].reshape(count, N)
        rs = r_sector[s:s + count * t].reshape(count, t)
        if space == "value":        # the sector's points are the period's first t
            assert np.allclose(g[:, :t], w, rtol=1e-9, atol=1e-9 * np.abs(w).max())
            assert np.allclose(g[:, t:], g[:, :t][:, ::-1])      # and their mirror images
            assert np.allclose(rb[:, :t], rs, rtol=1e-9, atol=1e-12 * np.abs(rs).max())
        else:                       # exp(+-i k phi) halves of cos(k phi)
            half = np.r_[1.0, 0.5 * np.ones(t - 1)][None, :, None]
            assert np.allclose(g[:, :t], half * w, atol=1e-9 * np.abs(w).max())
        a, s = a + count * N, s + count * t


def test_bloch_shift_equals_periodic_differentiation_on_a_longer_period():
    """A 4-fold state is also 2-fold: block 0 of its 2-fold period (plain
    periodic differentiation, harmonics 2k) holds blocks j = 0 and j = 2 of
    the 4-fold one (harmonics 4k and 4k + 2, the latter by the Bloch shift)."""
    rng = np.random.default_rng(5)
    four = Discretisation(FIG2, 4, 14, 10, 3)
    q4 = _state(four, rng)
    f4 = four.unpack(q4)
    two = Discretisation(FIG2, 2, 14, 10, 6)            # cos(2 k theta), k < 6
    c = four.basis.to_coefficients                      # 4-fold cosine k -> 2-fold 2k
    A = np.cos(np.outer(two.basis.phi, 2 * np.arange(3))) @ c
    q2 = two.pack(Fields(f4.W @ A.T, f4.phi_in @ A.T, f4.phi_out @ A.T, A @ f4.R))

    def finite(b):
        w = sla.eigvals(b.J, b.M.toarray())
        w = w[np.isfinite(w) & (np.abs(w) < 50)]
        return np.sort_complex(np.round(w, 6))

    longer = finite(block(two, q2, 3.0, 0))
    parts = np.sort_complex(np.concatenate([finite(block(four, q4, 3.0, 0)),
                                            finite(block(four, q4, 3.0, 2))]))
    assert longer.size == parts.size > 10
    assert np.allclose(longer, parts, atol=1e-4)
    shifted = np.sort_complex(np.concatenate([finite(block(four, q4, 3.0, 0)),
                                              finite(block(four, q4, 3.0, 1))]))
    assert shifted.size != longer.size or not np.allclose(longer, shifted, atol=1e-4)


# --- an axisymmetric state: block j holds the toolkit's harmonics |k m + j| ------------

@pytest.fixture(scope="module")
def axisymmetric_14():
    d = 14.0
    disc = Discretisation(FIG2, 7, 96, 24, 2)
    q = spread(disc, axisymmetric_branch(disc.with_theta(1), [d])[0].q)
    base = basestates.solve(FIG2, d)
    return disc, q, d, base


def _toolkit(base, m, count=2):
    P = assemble(base, m, model="coupled", N=64)
    s = eigen.solve(P.lhs, P.rhs, "dense")
    return np.sort(s.values[np.abs(s.values.imag) < 1e-8].real)[:count]


@pytest.mark.parametrize("j, harmonics", [(1, (6, 8)), (2, (5, 9)), (3, (4, 10))])
def test_each_block_holds_the_toolkit_eigenvalues_of_its_harmonics(axisymmetric_14, j,
                                                                   harmonics):
    disc, q, d, base = axisymmetric_14
    s = spectrum(block(disc, q, d, j), k=8)
    found = s.values.real
    assert np.abs(s.values.imag).max() < 1e-6
    for i, m in enumerate(harmonics):
        for lam in _toolkit(base, m, 2 if i == 0 else 1):      # the second: further up
            assert np.abs(found - lam).min() < 2e-5 * max(1.0, lam), (j, m, lam, found)
    # and not the harmonics of another block
    other = _toolkit(base, 7, 1)[0]
    assert np.abs(found - other).min() > 1e-3


FRICTION = FIG2.with_(tau=2.0, slip="complete")


@pytest.fixture(scope="module")
def sliding_18():
    d = 18.0
    disc = Discretisation(FRICTION, 7, 96, 24, 2)
    q = spread(disc, axisymmetric_branch(disc.with_theta(1), [d])[0].q)
    return disc, q, d, basestates.solve(FRICTION, d)


@pytest.mark.parametrize("j, harmonics", [(1, (6, 8)), (2, (5, 9)), (3, (4, 10))])
def test_with_friction_each_block_holds_the_toolkit_eigenvalues(sliding_18, j, harmonics):
    """tau = 2, complete slip: the toolkit's coupled operator carries the
    moving line's friction jumps (docs/derivation.md section 4), the block
    the 2-D jumps linearised by the dual arithmetic; without friction the
    eigenvalues differ by more than 1e-3."""
    disc, q, d, base = sliding_18
    s = spectrum(block(disc, q, d, j), k=8)
    found = s.values.real
    assert np.abs(s.values.imag).max() < 1e-6
    free = basestates.solve(FIG2, d)
    for i, m in enumerate(harmonics):
        for lam in _toolkit(base, m, 2 if i == 0 else 1):
            assert np.abs(found - lam).min() < 2e-5 * max(1.0, lam), (j, m, lam, found)
        assert np.abs(found - _toolkit(free, m, 1)[0]).min() > 1e-3


def _harmonic_one(base, N=64, kelvin=True):
    """The eigenvalues of harmonic 1 about an axisymmetric state by an
    independent 1-D discretisation on the toolkit's grid (its coupled model's
    rows, which it builds for m >= 2 only): the flat region's harmonic-1 Airy
    functions x, 1/x, x^3 and x log x (the power 2 - m = 1 degenerate), the
    line's jumps at m = 1 derived by hand for R = X + dR cos(theta) with the
    resonant gauge g_1 = 0 ((f X^2, f X, -nu f, -(1 - nu) f / X) per unit dR),
    and the point force's Kelvin field with k = f X dR / 2 cos(theta): its
    sigma_rr = -2 k / x on the base curvature in the W equation, its
    (1 - nu) / 2 x log(x) k taken from phi at the indenter
    (docs/postbuckling.md section 9, "Harmonic 1")."""
    m = 1
    grid = discretise(base.x_in, base.x_out, m, N)
    c, PD, D, xp = grid.c, grid.PD, grid.D, grid.xp
    w = grid.weights()[:, None]
    fld = base.sample(xp)
    bend = w * _bilaplacian(m, xp, PD, c)
    stress = w * (fld["sigma_rr"][:, None] * c ** 2 * PD[2]
                  + fld["sigma_tt"][:, None] * (c * PD[1] / xp[:, None] - (1 / xp ** 2)[:, None] * PD[0]))
    lhs_f, rhs_f = bend - stress, w * PD[0]
    Cf = np.array([D[0][-1], c * D[1][-1], D[0][0], c * D[1][0]])
    Zf = _clamped_basis(grid.N)
    brW = w * _bracket(m, xp, PD, c, fld["curvature"], fld["slope"] / xp)
    X, A, nu = base.x_out, base.A, base.nu
    # the flat region's harmonic-1 Airy functions x, 1/x, x^3, x log x (normalised at A)
    # with phi(A) = A phi'(A) = 0
    L = np.log(X / A)
    jets = [_power_derivs(p, X) * (X / A) ** p for p in (1, -1, 3)]
    jets.append(np.array([X / A * L, (L + 1) / A, 1 / (A * X), -1 / (A * X ** 2)]))
    H = np.array([[1.0, 1.0, 1.0, 0.0], [1.0, -1.0, 3.0, 1.0]])
    V = np.column_stack(jets) @ _null(H)
    outer = _span_rows(V / np.linalg.norm(V, axis=0))
    inner = _phi_inner_rows(m, base.x_in)
    Cp = np.vstack([inner @ _end_rows(D, c, 0), outer @ _end_rows(D, c, -1)])
    fr = base.friction
    Cpf = None
    if fr:
        dR = c ** 2 * D[2][-1] / base.line_reaction
        jump = outer @ (fr * np.array([X ** 2, X, -nu, -(1 - nu) / X]))
        rows = [np.zeros((2, grid.n)), -jump[:, None] * dR[None, :]]
        if kelvin:
            x0 = base.x_in
            b = (1 - nu) / 2 * fr * X / 2          # k = f X dR / 2 (cos), times (1 - nu) / 2
            log_jets = b * np.array([x0 * np.log(x0), np.log(x0) + 1, 1 / x0, -1 / x0 ** 2])
            rows[0] = -(inner @ log_jets)[:, None] * dR[None, :]
            lhs_f = lhs_f + w * (fr * X / xp * fld["curvature"])[:, None] * dR[None, :]
        Cpf = np.vstack(rows)
    b = Blocks(lhs_f, rhs_f, Cf, Zf, brW=brW, bend=bend, Cp=Cp, Zp=_null(Cp),
               kappa=12.0 * (1.0 - nu ** 2), Cpf=Cpf)
    P = reduce(grid, b, "coupled")
    s = eigen.solve(P.lhs, P.rhs, "dense")
    return np.sort(s.values[np.abs(s.values.imag) < 1e-8].real)


def test_with_friction_block_1_holds_harmonic_1_with_the_point_force(sliding_18):
    """Harmonic 1 of block j = 1 (the lifted region shifted sideways, which
    the friction resists with a net force that the indenter holds): its two
    lowest eigenvalues are the 1-D reference's to 2e-5 (measured 1e-7 at
    N = 96, 0.396702 and 1.899651), and without the Kelvin field they move
    by 7 %; frictionless, the same reference without friction (0.329518)."""
    from postbuckling.spectra import _dominant
    disc, q, d, base = sliding_18
    b = block(disc, q, d, 1)
    s = spectrum(b, k=8)
    ones = np.sort([v.real for v, y in zip(s.values, s.vectors.T) if _dominant(b, y) == 1])
    ref = _harmonic_one(base, 96)
    np.testing.assert_allclose(ones[:2], ref[:2], rtol=2e-5)
    assert abs(_harmonic_one(base, 96, kelvin=False)[0] / ones[0] - 1) > 0.05
    free = basestates.solve(FIG2, d)
    assert abs(_harmonic_one(free, 96)[0] / ones[0] - 1) > 0.1


def test_frictionless_block_1_holds_harmonic_1_of_the_reference(axisymmetric_14):
    from postbuckling.spectra import _dominant
    disc, q, d, base = axisymmetric_14
    b = block(disc, q, d, 1)
    s = spectrum(b, k=8)
    ones = np.sort([v.real for v, y in zip(s.values, s.vectors.T) if _dominant(b, y) == 1])
    np.testing.assert_allclose(ones[:2], _harmonic_one(base, 96)[:2], rtol=2e-5)


def test_block_zero_of_an_axisymmetric_state_holds_the_m_harmonic_twice(axisymmetric_14):
    disc, q, d, base = axisymmetric_14
    s = spectrum(block(disc, q, d, 0), k=6)
    lam7 = _toolkit(base, 7, 1)[0]
    near = np.sort(np.abs(s.values.real - lam7))
    assert near[1] < 2e-5 and near[2] > 1e-3          # cos and sin of 7 theta: a pair


def test_on_period_spreads_an_axisymmetric_state_and_block_refuses_j(axisymmetric_14):
    disc, q, d, _ = axisymmetric_14
    f = on_period(disc, q)
    assert f.W.shape == (disc.n_in, 2 * disc.n_theta)
    assert np.allclose(f.W, f.W[:, :1])
    with pytest.raises(ValueError, match="j = 4"):
        block(disc, q, d, 4)
