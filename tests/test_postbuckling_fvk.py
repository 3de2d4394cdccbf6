"""postbuckling.fvk, newton, axisymmetric, observables: the discrete equations.

Check 1 of the issue lives here: with theta-dependence off the 2-D
discretisation reproduces basestates' R and F, spectrally in n_in.
"""
import numpy as np
import pytest

import basestates
from basestates import Problem
from postbuckling.axisymmetric import axisymmetric_branch, spread
from postbuckling.fvk import (Discretisation, Fields, _flat, harmonic_rows, jacobian, residual,
                              row_blocks)
from postbuckling.observables import energy, force

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


@pytest.mark.parametrize("dealias", [False, True])
def test_jacobian_equals_finite_differences_column_by_column(dealias):
    d = Discretisation(FIG2.with_(tau=1.0) if dealias else FIG2, 7, 14, 10, 3, dealias)
    rng = np.random.default_rng(0)
    q = rng.normal(size=d.size) * 0.1
    q[-3:] = 8 + 0.3 * np.cos(d.basis.phi) + 0.1 * np.cos(2 * d.basis.phi)
    J = jacobian(d, q, 3.0)
    e = 1e-6
    for j in range(d.size):
        dq = np.zeros(d.size)
        dq[j] = e
        col = (residual(d, q + dq, 3.0) - residual(d, q - dq, 3.0)) / (2 * e)
        assert np.abs(col - J[:, j]).max() <= 1e-6 * max(1.0, np.abs(J[:, j]).max()), j


@pytest.fixture(scope="module")
def reference():
    """basestates at high resolution: R and F at d/h = 8, 16."""
    return {d: basestates.solve(FIG2, d, N=160) for d in (8.0, 16.0)}


def _errors(n_in, reference):
    one = Discretisation(FIG2, 7, n_in, 16, 1)
    out = []
    for s in axisymmetric_branch(one, [8.0, 16.0]):
        ref = reference[s.delta]
        R = one.unpack(s.q).R[0]
        out.append(max(abs(R / ref.X - 1), abs(force(one, s.q) / ref.F - 1)))
    return np.array(out)


def test_axisymmetric_state_equals_basestates_and_converges_spectrally(reference):
    errs = {n: _errors(n, reference) for n in (32, 48, 64)}
    assert np.all(errs[64] < 1e-5)                    # measured 2.5e-6, 6e-6 (README)
    assert np.all(errs[48] < errs[32]) and np.all(errs[64] < errs[48])
    # spectral: each 16 more points gain more than a factor 5 at d/h = 16
    assert errs[48][1] < errs[32][1] / 5 and errs[64][1] < errs[48][1] / 5


def test_spread_axisymmetric_state_solves_the_2d_equations():
    one = Discretisation(FIG2, 7, 32, 12, 1)
    d = Discretisation(FIG2, 7, 32, 12, 5)
    s = axisymmetric_branch(one, [10.0])[0]
    q = spread(d, s.q)
    # a Newton step on the 2-D grid does not move it (the residual itself is
    # rounding-dominated: fourth derivatives on collocation points)
    step = np.linalg.solve(jacobian(d, q, 10.0), -residual(d, q, 10.0))
    assert np.abs(step).max() < 1e-9 * np.abs(q).max()
    assert force(d, spread(d, s.q)) == pytest.approx(force(one, s.q), rel=1e-9)


def _energy_slope_error(n_in, delta=10.0, h=1e-3):
    one = Discretisation(FIG2, 7, n_in, 16, 1)
    s = axisymmetric_branch(one, [delta - h, delta, delta + h])
    dE = (energy(one, s[2].q, s[2].delta) - energy(one, s[0].q, s[0].delta)) / (2 * h)
    return abs(dE / force(one, s[1].q) - 1)


def test_energy_derivative_is_the_indenter_force():
    """dE/d delta = F: the energy and the force are independent formulas; the
    gap closes with resolution (measured 1.1e-4 at n_in = 48, 1.7e-6 at 64)."""
    coarse, fine = _energy_slope_error(48), _energy_slope_error(64)
    assert fine < 1e-5 and fine < coarse / 10


def test_axisymmetric_branch_below_its_start_is_the_state_there():
    """It used to return the start state for a lower lift ([16, 8] -> [16, 16]):
    now it continues down to it, the same state as from the plate; a lift on
    the wrong side of the first is refused."""
    from postbuckling.axisymmetric import axisymmetric_branch
    from postbuckling.continuation import discretisation
    from postbuckling import Settings
    one = discretisation(Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0), 7, Settings(n_in=40), 1)
    start = axisymmetric_branch(one, [16.0])[0]
    down = axisymmetric_branch(one, [8.0], start=start)[0]
    fresh = axisymmetric_branch(one, [8.0])[0]
    assert down.delta == 8.0
    assert np.max(np.abs(down.q - fresh.q)) < 1e-8 * np.abs(fresh.q).max()
    with pytest.raises(ValueError, match="decrease strictly"):
        axisymmetric_branch(one, [8.0, 17.0], start=start)
    two = axisymmetric_branch(one, [16.5, 17.0], start=start)
    assert [s.delta for s in two] == [16.5, 17.0]


def test_punch_rows_annihilate_exactly_the_regular_michell_jets():
    """The punch's in-plane condition per harmonic n: its two rows vanish on
    the scaled jets x0^j d^j/dx^j (x/x0)^p at x0 (j = 0..3) of the regular
    solutions p = n, n + 2, and on no other power (p = -n, n + 1: the
    singular or foreign ones).  The jets are computed independently, by
    differentiating the polynomial (x/x0)^p."""
    from numpy.polynomial import Polynomial
    x0 = 0.32
    disc = Discretisation(Problem(nu=0.47, x0=x0, A=33.5, tau=0.0), 7, 24, 12, 4)

    def jets(p):
        if p < 0:       # (x/x0)^p, p < 0: derivatives by the power rule on x^p
            return np.array([np.prod([p - i for i in range(j)]) for j in range(4)], float)
        f = Polynomial([0] * p + [x0 ** -p])
        return np.array([x0 ** j * f.deriv(j)(x0) for j in range(4)])
    for rows, n in zip(disc.punch_rows, disc.basis.wavenumbers):
        n = int(n)
        for p in (n, n + 2):
            assert np.max(np.abs(rows @ jets(p))) < 1e-10 * max(1.0, np.abs(jets(p)).max())
        for p in ((-n, n + 1) if n else (1,)):
            assert np.max(np.abs(rows @ jets(p))) > 1e-6 * np.linalg.norm(jets(p))


def test_harmonic_rows_take_the_cosine_coefficient_of_value_rows_only():
    """Rows whose values over theta mix harmonics 0, 1, 2: a value block gives
    its cos(m theta) coefficient, a coefficient block its entry k = 1."""
    disc = Discretisation(Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0), 7, 20, 10, 4)
    t, phi = disc.n_theta, disc.basis.phi
    rows = []
    expect = []
    for count, space in disc.row_spaces:
        for r in range(count):
            c = np.array([1.0 + r, 0.5 * (r + 1), -0.25, 0.0])    # coefficients k = 0..3
            if space == "value":
                rows.append(np.cos(np.outer(phi, np.arange(t))) @ c)
            else:
                rows.append(c)
            expect.append(c[1])
    matrix = np.concatenate(rows)[:, None]
    got = harmonic_rows(disc, matrix)
    assert np.allclose(got[:, 0], expect, atol=1e-12)


@pytest.mark.parametrize("tau", [0.0, 2.0])
def test_the_sheet_touches_the_plane_flat_at_the_detachment_line(tau):
    """W = W_x = W_xx = 0 at x = R(theta) on a converged state, to rounding
    (a condition imposed one node inside R would leave W(R) ~ 1e-8 at
    n_in = 64: mutmut on fvk.row_blocks)."""
    pr = FIG2.with_(tau=tau, slip="complete")
    disc = Discretisation(pr, 7, 48, 16, 1)
    s = axisymmetric_branch(disc, [12.0])[0]
    f = disc.unpack(s.q)
    inner, _ = disc.patches(f.R)
    Wx = inner.dx(f.W)
    scale = s.delta
    assert abs(f.W[-1, 0]) < 1e-12 * scale
    assert abs(Wx[-1, 0]) * f.R[0] < 1e-10 * scale
    assert abs(inner.dx(Wx)[-1, 0]) * f.R[0] ** 2 < 1e-9 * scale


def _band_limited(disc, R0=6.0):
    """Random fields of the grid's n_theta harmonics on a circle R = R0."""
    rng = np.random.default_rng(3)
    q = rng.normal(size=disc.size)
    q[-disc.n_theta:] = R0
    return q


@pytest.mark.parametrize("tau, n", [(0.0, 4), (1.0, 4), (0.0, 2)])
def test_dealiased_rows_are_the_exact_galerkin_projection_of_the_residual(tau, n):
    """On a circle the equations are quadratic in band-limited fields
    (harmonics < n): the 3/2 rule projects their residual exactly.  The
    reference is the projection computed on four times the points; the
    collocated residual differs from it by the aliasing."""
    pr = Problem(nu=0.47, x0=0.32, A=12.0, tau=tau)
    disc = Discretisation(pr, 5, 14, 10, n, True)
    colloc = Discretisation(pr, 5, 14, 10, n)
    wide = Discretisation(pr, 5, 14, 10, 4 * n)
    q = _band_limited(disc)
    f = disc.unpack(q)
    k = np.arange(n)
    I = np.cos(np.outer(wide.basis.phi, k)) @ disc.basis.to_coefficients
    P = np.cos(np.outer(disc.basis.phi, k)) @ wide.basis.to_coefficients[:n]
    on_wide = Fields(f.W @ I.T, f.phi_in @ I.T, f.phi_out @ I.T, I @ f.R)
    rows = []
    for b, (_, space) in zip(row_blocks(wide, on_wide, 2.0), disc.row_spaces):
        rows.append(np.ravel(b @ P.T if space == "value" else b[:, :n]))
    exact = np.concatenate(rows)
    got = residual(disc, q, 2.0)
    scale = np.abs(exact).max()
    assert np.abs(got - exact).max() < 1e-11 * scale
    if n > 2:
        assert np.abs(residual(colloc, q, 2.0) - exact).max() > 1e-3 * scale
    else:
        # on two points the aliased harmonic 2m of a circle's quadratic
        # terms vanishes at the points: collocation is exact there; a wavy
        # line (the mapping is not quadratic in R) tells the two forms apart
        q[-n:] = 6.0 + 0.5 * np.cos(disc.basis.phi)
        assert np.abs(residual(disc, q, 2.0) - residual(colloc, q, 2.0)).max() > 1e-6 * scale


def test_dealiasing_leaves_an_axisymmetric_state_and_its_bifurcation_alone():
    """theta-independent fields have no aliasing: the two forms agree, and so
    does the harmonic-m Jacobian on which the bifurcation is found."""
    disc, colloc = (Discretisation(FIG2, 7, 40, 16, 4, d) for d in (True, False))
    one = Discretisation(FIG2, 7, 40, 16, 1)
    s = axisymmetric_branch(one, [14.0])[0]
    q = spread(disc, s.q * 1.01)               # off the solution: a residual of size
    J, Jc = jacobian(disc, q, 14.0), jacobian(colloc, q, 14.0)
    # rows of collocated fourth derivatives: the two evaluations differ by
    # rounding (measured 4e-8 of the largest row); an angular error is O(1)
    ref = residual(colloc, q, 14.0)
    np.testing.assert_allclose(residual(disc, q, 14.0), ref, atol=1e-6 * np.abs(ref).max())
    np.testing.assert_allclose(harmonic_rows(disc, J), harmonic_rows(colloc, Jc),
                               atol=1e-9 * np.abs(Jc).max())


@pytest.mark.parametrize("dealias", [False, True])
def test_the_jacobian_in_column_batches_is_the_jacobian(dealias, monkeypatch):
    """Memory is bounded by assembling the field columns in batches (fvk._CHUNK):
    the same matrix whatever the batch."""
    import postbuckling.fvk as fvk
    d = Discretisation(FIG2.with_(tau=1.0), 7, 14, 10, 3, dealias)
    rng = np.random.default_rng(2)
    q = rng.normal(size=d.size) * 0.1
    q[-3:] = 8 + 0.3 * np.cos(d.basis.phi)
    whole = jacobian(d, q, 3.0)
    monkeypatch.setattr(fvk, "_CHUNK", 14 * 5 * 7)          # 7 columns a batch
    np.testing.assert_allclose(jacobian(d, q, 3.0), whole, rtol=0,
                               atol=1e-13 * np.abs(whole).max())


def _floor(disc, q, delta, evaluate, steps=6):
    """The largest scaled update of Newton steps 3 .. ``steps`` from a
    converged state on fixed LU factors (the first two finish the solve to
    below its tolerance): the update at which Newton stops shrinking."""
    import scipy.linalg as sl

    from postbuckling.newton import unknown_sizes
    lu, s, x, out = sl.lu_factor(jacobian(disc, q, delta)), unknown_sizes(disc, q), q.copy(), []
    for _ in range(steps):
        dx = sl.lu_solve(lu, evaluate(x))
        x = x - dx
        out.append(np.abs(dx / s).max())
    return max(out[2:])


@pytest.mark.skipif(np.finfo(np.longdouble).eps > 1e-18,
                    reason="long double is double on this platform: no extended residual")
def test_the_residual_in_extended_precision_lowers_newtons_floor():
    """The equilibrated Jacobian of (96, 36) has condition number 7e12 (N^7 of
    the collocated fourth derivatives): evaluated in float64 the residual's
    rounding keeps Newton's update near 1e-11..1e-10 of the unknowns, in long
    double near 1e-14 (docs/postbuckling.md section 5, "Newton's floor")."""
    one = Discretisation(FIG2, 7, 96, 36, 1)
    s = axisymmetric_branch(one, [14.0])[0]
    def plain(x):                                   # the same rows in float64
        return _flat(row_blocks(one, one.unpack(x), s.delta))
    assert residual(one, s.q, s.delta).dtype == np.float64
    extended = _floor(one, s.q, s.delta, lambda x: residual(one, x, s.delta))
    double = _floor(one, s.q, s.delta, plain)
    assert extended < 1e-12 and extended < double / 30, (extended, double)
