"""postbuckling/friction.py: the jumps of the Airy function across a wavy
detachment line, checked against the physical conditions they stand for,
evaluated independently (Cartesian-free polar stresses from local polynomial
fits of the two Airy functions, no chain rule of the module's)."""
import numpy as np
import pytest

from postbuckling import friction
from postbuckling.angular import Sector

NU, F = 0.47, 0.1
M, N_THETA = 5, 24


def _line():
    basis = Sector(M, N_THETA)
    th = basis.points
    R = 1.2 + 0.08 * np.cos(M * th) - 0.03 * np.cos(2 * M * th)
    return basis, R


def _jump_field(basis, R):
    """D = Phi_in - Phi_out near the line: sum_k J_k(theta) (r - R(theta))^k / k!,
    with J_k and R interpolated in theta (trigonometric interpolants).  The
    conditions are linear in (Phi, V), so they hold for the pair (Phi_out + D,
    V_in = 0; Phi_out, V_out = -f r) for every Phi_out iff they hold for
    (D, V = f r)."""
    J = friction.jumps(basis, R, F, NU)
    C = basis.to_coefficients
    cJ = [C @ j for j in J]
    cR = C @ R

    def D(r, t):
        z = r - basis.evaluate(cR, t)
        return sum(basis.evaluate(c, t) * z ** k / [1, 1, 2, 6][k] for k, c in enumerate(cJ))

    return D, cR


def _jets(phi, r0, t0, h=0.01, n=13):
    """Polar derivatives d^(a+b) phi / dr^a dt^b at (r0, t0), a + b <= 3, from a
    least-squares tensor polynomial of degree n - 1 on an n x n grid of spacing
    h (fitted in the scaled variable u = s / (n h / 2) on [-1, 1])."""
    half = h * (n - 1) / 2
    u = np.linspace(-1, 1, n)
    uu, vv = np.meshgrid(u, u, indexing="ij")
    vals = np.array([[float(np.squeeze(phi(r0 + half * a, np.array([t0 + half * b]))))
                      for b in u] for a in u])
    V = np.polynomial.polynomial.polyvander2d(uu.ravel(), vv.ravel(), [n - 1, n - 1])
    c = np.linalg.lstsq(V, vals.ravel(), rcond=None)[0].reshape(n, n)
    fact = [1, 1, 2, 6]
    return {(a, b): c[a, b] * fact[a] * fact[b] / half ** (a + b)
            for a in range(4) for b in range(4) if a + b <= 3}


def _physics(d, r, V, Vr, Rp):
    """Traction on the line (normal ~ e_r - R'/r e_t), trace of stress and
    d_n psi (psi = lap Phi + (1 - nu) V) from the polar jets d."""
    srr = d[1, 0] / r + d[0, 2] / r ** 2 + V
    stt = d[2, 0] + V
    srt = -(d[1, 1] / r - d[0, 1] / r ** 2)
    n = np.array([1.0, -Rp / r]) / np.hypot(1.0, Rp / r)
    traction = np.array([srr * n[0] + srt * n[1], srt * n[0] + stt * n[1]])
    lap_r = d[3, 0] + d[2, 0] / r - d[1, 0] / r ** 2 + d[1, 2] / r ** 2 - 2 * d[0, 2] / r ** 3
    lap_t = d[2, 1] + d[1, 1] / r + d[0, 3] / r ** 2
    psi_r = lap_r + (1 - NU) * Vr
    psi_t = lap_t                         # V depends on r only
    dn_psi = (psi_r * n[0] + psi_t / r * n[1])
    return traction, srr + stt, dn_psi


@pytest.mark.parametrize("t0", [0.07, 0.31, 0.5])
def test_the_jumps_make_traction_strain_and_rotation_continuous_on_a_wavy_line(t0):
    basis, R = _line()
    D, cR = _jump_field(basis, R)
    r0 = float(basis.evaluate(cR, t0)[0])
    k = basis.wavenumbers
    Rp = float((-k * np.sin(k * t0)) @ cR)                 # R'(t0) of the interpolant
    d = _jets(D, r0, t0)
    traction, trace, dn_psi = _physics(d, r0, F * r0, F, Rp)     # [V] = f r, [V_r] = f
    scale = F * r0
    # the fit's own floor (measured): 1e-12 for the second derivatives, 6e-9
    # for the third; a wrong term would be O(f) (the 'bare' values below)
    np.testing.assert_allclose(traction, 0, atol=1e-9 * scale)
    np.testing.assert_allclose(trace, 0, atol=1e-9 * scale)
    np.testing.assert_allclose(dn_psi, 0, atol=1e-7 * F)
    # each condition is one that the friction would break without its jump
    bare = _physics(d, r0, 0.0, 0.0, Rp)
    assert np.abs(bare[0]).max() > 0.5 * scale and abs(bare[1]) > scale
    assert abs(bare[2]) > 0.1 * F


# --- harmonic 1: a line that is not m-fold symmetric ------------------------------------

class _Circle(Sector):
    """The cosine basis of the whole circle (harmonics 0, 1, 2, ...): a Sector
    with m = 1, which the solver refuses (harmonic 1 needs the point force)."""

    def __post_init__(self):
        pass


def _shifted_line():
    basis = _Circle(1, 24)
    th = basis.points
    R = 1.2 + 0.09 * np.cos(th) + 0.05 * np.cos(2 * th) - 0.02 * np.cos(3 * th)
    return basis, R


def _r2_cos1(basis, R):
    """The coefficient of cos(theta) of R^2, by quadrature of the interpolant."""
    t = np.linspace(0, 2 * np.pi, 4001)[:-1]
    Rt = basis.evaluate(basis.to_coefficients @ R, np.abs(np.angle(np.exp(1j * t))))
    return 2 * np.mean(Rt ** 2 * np.cos(t))


@pytest.mark.parametrize("t0", [0.21, 1.3, 2.6])
def test_with_harmonic_1_the_jumps_and_the_secular_field_make_the_line_conditions_hold(t0):
    """A line with harmonic 1 (a shifted lifted region): g resonates, and the
    lifted Airy function carries the multivalued x theta k'(theta), k = f c1 / 4
    cos(theta) with c1 the cos(theta) coefficient of R^2 (computed here by
    quadrature, not by the module).  With it added to the jumps' field, the
    traction, the trace and d_n psi are continuous; without it, or with the
    old (non-resonant) corrections left out, they are not."""
    basis, R = _shifted_line()
    c1 = _r2_cos1(basis, R)
    np.testing.assert_allclose(friction.point_force(basis, R, F),
                               F * c1 / 4 * np.cos(basis.points), rtol=1e-10, atol=1e-14)
    D, cR = _jump_field(basis, R)

    def total(r, t, secular=1.0):
        return D(r, t) + secular * r * t * (-F * c1 / 4 * np.sin(t))       # x theta k'

    r0 = float(basis.evaluate(cR, t0)[0])
    k = basis.wavenumbers
    Rp = float((-k * np.sin(k * t0)) @ cR)
    scale = F * r0
    traction, trace, dn_psi = _physics(_jets(total, r0, t0), r0, F * r0, F, Rp)
    np.testing.assert_allclose(traction, 0, atol=1e-9 * scale)
    np.testing.assert_allclose(trace, 0, atol=1e-9 * scale)
    np.testing.assert_allclose(dn_psi, 0, atol=1e-7 * F)
    bare = _physics(_jets(lambda r, t: total(r, t, 0.0), r0, t0), r0, F * r0, F, Rp)
    assert np.abs(bare[0]).max() > 1e-3 * scale


def _kelvin_airy(k1, nu):
    """x theta k' + (1 - nu) / 2 x log(x) k for k = k1 cos(theta)."""
    return lambda r, t: k1 * (-r * t * np.sin(t) + (1 - nu) / 2 * r * np.log(r) * np.cos(t))


@pytest.mark.parametrize("r0, t0", [(0.7, 0.4), (2.5, 2.2)])
def test_the_kelvin_field_is_the_plane_stress_point_force_that_balances_the_friction(r0, t0):
    """The stresses of the Kelvin field (polar jets of its Airy function by a
    local fit) are kelvin_stresses', and are the textbook plane-stress Kelvin
    solution of a point force P e_x, sigma_rr = -(3 + nu) P cos / (4 pi r),
    sigma_tt = (1 - nu) P cos / (4 pi r), sigma_rt = (1 - nu) P sin / (4 pi r)
    (single-valued displacement), with P the friction's net force on the
    region inside the line, f int (R^2 / 2) cos(theta) dtheta (quadrature)."""
    basis, R = _shifted_line()
    c1 = _r2_cos1(basis, R)
    k1 = F * c1 / 4
    d = _jets(_kelvin_airy(k1, NU), r0, t0)
    srr = d[1, 0] / r0 + d[0, 2] / r0 ** 2
    stt = d[2, 0]
    srt = -(d[1, 1] / r0 - d[0, 1] / r0 ** 2)
    mine = friction.kelvin_stresses(k1 * np.cos(t0), -k1 * np.sin(t0), r0, NU)
    np.testing.assert_allclose([srr, stt, srt], mine, rtol=1e-8, atol=1e-10 * abs(k1))
    t = np.linspace(0, 2 * np.pi, 4001)[:-1]
    Rt = basis.evaluate(basis.to_coefficients @ R, np.abs(np.angle(np.exp(1j * t))))
    P = F * np.mean(Rt ** 2 / 2 * np.cos(t)) * 2 * np.pi
    text = np.array([-(3 + NU) * np.cos(t0), (1 - NU) * np.cos(t0), (1 - NU) * np.sin(t0)]) \
        * P / (4 * np.pi * r0)
    np.testing.assert_allclose(mine, text, rtol=1e-9)


def test_only_harmonic_1_resonates():
    """The net friction force exists only on a line with harmonic 1: an m-fold
    sector (m >= 2) has none, a Bloch block j = 1 has it in its changes."""
    from postbuckling.dual import Pair
    assert not friction.resonant(np.array([0, 7, 14, 21]))
    assert friction.resonant(np.array([0, 1, 2]))
    assert friction.resonant(np.array([-1, 6, 8]))
    assert friction.resonant(Pair(np.array([0, 7]), np.array([1, 6, 8])))
    assert not friction.resonant(Pair(np.array([0, 7]), np.array([2, 5, 9])))


def test_on_a_circle_the_jumps_are_the_axisymmetric_conditions():
    basis = Sector(M, 4)
    X = 7.3
    J = friction.jumps(basis, np.full(4, X), F, NU)
    np.testing.assert_allclose(J[0], -2 * F * X ** 3 / 3)
    np.testing.assert_allclose(J[1], -F * X ** 2)          # sigma_rr continuous
    np.testing.assert_allclose(J[2], -F * X)               # sigma_tt continuous
    np.testing.assert_allclose(J[3], -(1 - NU) * F)        # no dislocation (psi_r continuous)


def test_the_jumps_are_linear_in_the_friction_and_vanish_without_it():
    basis, R = _line()
    J1 = friction.jumps(basis, R, F, NU)
    J2 = friction.jumps(basis, R, 2 * F, NU)
    for a, b in zip(J1, J2):
        np.testing.assert_allclose(b, 2 * a, rtol=1e-12, atol=1e-15)
    assert all(np.all(j == 0) for j in friction.jumps(basis, R, 0.0, NU))


def test_flat_source_and_edge_slope_are_the_particular_solution():
    """The toolkit's sliding annulus sigma_rr = -(2 + nu) f x / 3, sigma_tt =
    -(1 + 2 nu) f x / 3 is Phi_r = (1 - nu) f x^2 / 3: its grad^4 is the source."""
    x = np.linspace(2.0, 9.0, 7)
    # grad^4 of Phi with Phi_r = c x^2: lap Phi = 3 c x, lap^2 = 3 c / x
    c = (1 - NU) * F / 3
    np.testing.assert_allclose(friction.flat_source(x, F, NU), 3 * c / x)
    A = 33.5
    # Phi(A) = 0 and sigma_rr(A) = Phi_r / A - f A = 0
    assert friction.edge_slope(A, F) / A - F * A == pytest.approx(0.0, abs=1e-12)


def test_the_2d_bifurcation_with_friction_is_the_toolkits_with_the_line_jumps(monkeypatch):
    """The Fig. 2 sheet with its friction (mu = 0.32, m* = 8): the 2-D solver's
    bifurcation (n_in = 80) is the toolkit's d_w(8) to 1e-5 (measured 1e-6);
    the toolkit without the moving line's friction jumps is off by more than
    10 times that (measured 4e-4)."""
    from basestates import Sheet
    from stability import find_threshold
    import stability.operator as op
    from postbuckling.bifurcation import locate
    from postbuckling.continuation import discretisation
    from postbuckling.settings import DEFAULTS

    pr = Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3,
                             mu=0.32).problem()
    lin = find_threshold(pr)
    assert lin.m == 8
    two_d = locate(discretisation(pr, 8, DEFAULTS.with_(n_in=80), 2),
                   (0.95 * lin.d_w_over_h, 1.05 * lin.d_w_over_h)).delta
    assert two_d == pytest.approx(lin.d_w_over_h, rel=1e-5)
    monkeypatch.setattr(op, "line_jumps", lambda m, X, f, nu: np.zeros(4))
    old = find_threshold(pr).d_w_over_h
    assert abs(two_d / old - 1) > 1e-4


def test_the_axisymmetric_2d_state_with_friction_is_basestates_complete_slip():
    """tau = 2: R and F~ of the 2-D solver at n_theta = 1 against basestates
    (complete slip, N = 160): 4e-11 and 7e-9 at n_in = 96 (measured)."""
    import basestates
    from basestates import Problem
    from postbuckling.axisymmetric import axisymmetric_branch
    from postbuckling.fvk import Discretisation
    from postbuckling.observables import force

    pr = Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0, slip="complete")
    disc = Discretisation(pr, 7, 96, 24, 1)
    s = axisymmetric_branch(disc, [14.0])[0]
    ref = basestates.solve(pr, 14.0, N=160)
    assert disc.unpack(s.q).R[0] == pytest.approx(ref.X, rel=1e-9)
    assert force(disc, s.q) == pytest.approx(ref.F, rel=1e-7)
    free = basestates.solve(pr.with_(tau=0.0), 14.0, N=160)       # and friction matters
    assert abs(free.X / ref.X - 1) > 1e-2


def test_the_lifts_below_the_slip_onset_are_refused_with_friction():
    from basestates import Problem, slip_onset
    from postbuckling.continuation import check_slip

    pr = Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0)
    d_star = slip_onset(pr)
    with pytest.raises(ValueError, match="below the slip onset"):
        check_slip(pr, [0.9 * d_star, 20.0])
    check_slip(pr, [1.01 * d_star])                          # complete slip there
    check_slip(pr.with_(slip="complete"), [1.0])             # asked for


def test_a_sheet_that_wrinkles_before_it_slides_everywhere_is_refused():
    """a/l_g = 100, tau = 1: d*/h = 32.2 above d_w/h ~ 21 (README's per-mode
    table): the branch would carry a partial-slip history."""
    from basestates import Problem
    from postbuckling.continuation import follow
    from postbuckling.settings import Settings

    pr = Problem(nu=0.47, x0=0.3, A=100.0, tau=1.0)
    with pytest.raises(ValueError, match="wrinkles at d_w/h = .* before it slides everywhere"):
        follow(pr, 8, [33.0], Settings(n_in=40, n_out=16, n_theta=4))


@pytest.mark.parametrize("m", [2, 5, 9])
def test_the_toolkits_line_jumps_are_the_linearised_2d_jumps(m):
    """stability.operator.line_jumps (linearised by hand) against the complex-
    step derivative of friction.jumps along R = X + eps cos(m theta), plus the
    base state's jumps of the next derivative carried to the moved line
    ([Phi0'''' ] = (1 - nu) f / X from the field equations at X)."""
    from stability.operator import line_jumps

    basis = Sector(m, 6)
    X, h = 7.3, 1e-30
    c = np.cos(m * basis.points)
    J = friction.jumps(basis, X + 1j * h * c, F, NU)
    dJ = [basis.harmonic(np.imag(j) / h, 1) for j in J]          # cos(m theta) parts
    base_next = [-F * X ** 2, -F * X, -(1 - NU) * F, (1 - NU) * F / X]
    expected = [dJ[k] - base_next[k] for k in range(4)]
    np.testing.assert_allclose(line_jumps(m, X, F, NU), expected, rtol=1e-10, atol=1e-14)
