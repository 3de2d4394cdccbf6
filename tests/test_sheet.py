"""Parameters: SI sheet, presets, dimensionless problem and their validation."""
import math

import pytest

from basestates import MATERIALS, Problem, Sheet


def mold_star(**kw):
    args = dict(h=0.27e-3, a=0.104, r_ind=1e-3)
    args.update(kw)
    return Sheet.from_material("mold_star_15", **args)


def test_mold_star_lengths():
    s = mold_star()
    # the paper quotes l_g ~ 3.1 mm for this sheet (SM I)
    assert abs(s.l_g - 3.1e-3) < 0.05e-3
    B = 477e3 * 0.27e-3 ** 3 / (12 * (1 - 0.47 ** 2))
    assert math.isclose(s.B, B, rel_tol=1e-12)
    assert math.isclose(s.tau, 0.32 * 0.104 * 0.27e-3 / s.l_g ** 2, rel_tol=1e-12)
    p = s.problem()
    assert p.nu == 0.47 and math.isclose(p.A, 0.104 / s.l_g) and math.isclose(p.x0, 1e-3 / s.l_g)


def test_table_one_presets():
    assert set(MATERIALS) >= {"htv4000", "mold_star_15", "elite_double_8", "ecoflex_00_20", "urethane"}
    assert MATERIALS["elite_double_8"]["nu"] == 0.49


def test_urethane_needs_density():
    with pytest.raises(ValueError, match="rho"):
        Sheet.from_material("urethane", h=2e-3, a=0.1, mu=0.3)
    s = Sheet.from_material("urethane", h=2e-3, a=0.1, mu=0.3, rho=1200.0)
    assert s.E == 3780e3 and s.nu == 0.29


@pytest.mark.parametrize("nu", [0.51, -1.0, 1.2])
def test_bad_nu(nu):
    with pytest.raises(ValueError, match="nu"):
        Problem(nu=nu)
    with pytest.raises(ValueError, match="nu"):
        Sheet(E=1e5, nu=nu, rho=1e3, h=1e-3, a=0.1)


@pytest.mark.parametrize("name", ["E", "rho", "h", "a"])
def test_non_positive_si(name):
    args = dict(E=1e5, nu=0.4, rho=1e3, h=1e-3, a=0.1)
    args[name] = 0.0
    with pytest.raises(ValueError, match=rf"^{name} = 0\.0: must be a positive"):
        Sheet(**args)


def test_indenter_wider_than_sheet():
    with pytest.raises(ValueError, match="r_ind"):
        Sheet(E=1e5, nu=0.4, rho=1e3, h=1e-3, a=0.01, r_ind=0.02)
    with pytest.raises(ValueError, match="A = a / l_g"):
        Problem(x0=2.0, A=1.0)


def test_negative_friction():
    with pytest.raises(ValueError, match="mu"):
        Sheet(E=1e5, nu=0.4, rho=1e3, h=1e-3, a=0.1, mu=-0.1)
    with pytest.raises(ValueError, match="tau"):
        Problem(tau=-1.0)


def test_point_indenter_refused_with_a_remedy_that_works():
    with pytest.raises(ValueError, match="small indenter such as x0 = 0.1"):
        Problem(x0=0.0)
    from basestates import solve
    assert solve(Problem(x0=0.1), 16.0).converged        # the suggestion converges
