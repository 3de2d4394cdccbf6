"""postbuckling.newton: the Jacobian's product by the complex step, and
Newton's GMRES steps on kept factors (grids of KRYLOV_SIZE unknowns and
more) landing on the states of plain LU steps."""
import numpy as np
import pytest

import postbuckling.newton as pn
from basestates import Problem
from postbuckling import Settings, follow
from postbuckling.fvk import jacobian
from postbuckling.indicators import energy_balance
from postbuckling.pencil import SHIFT, mass, shifted_factors

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
COARSE = Settings(n_in=48, n_out=16, n_theta=6, dealias=False).fixed()
LIFTS = [17.5, 18.5]


def _counted(monkeypatch):
    calls = []

    def counting(disc, q, delta):
        calls.append(disc.size)
        return jacobian(disc, q, delta)
    monkeypatch.setattr(pn, "jacobian", counting)
    return calls


@pytest.fixture(scope="module")
def plain():
    b = follow(FIG2, 7, LIFTS, COARSE)
    assert b.complete and all(s.wrinkled and s.iterations for s in b.steps)
    return b


def test_the_product_is_the_assembled_jacobian_times_the_vector(plain):
    """jvp(q, delta, v) = J v for the fields' columns (analytic in J) and
    R's (complex step in J alike), at a wrinkled state."""
    s = plain.steps[-1]
    disc = plain.grid(s)
    J = jacobian(disc, s.q, s.d_over_h)
    rng = np.random.default_rng(0)
    for v in (rng.standard_normal(disc.size), np.eye(disc.size)[-1]):   # the last: R's
        ref = J @ v
        assert np.abs(pn.jvp(disc, s.q, s.d_over_h, v) - ref).max() \
            < 1e-10 * np.abs(J).max() * np.abs(v).max()
        assert np.abs(ref).max() > 0


def test_gmres_steps_on_kept_factors_follow_the_same_branch_with_fewer_jacobians(
        plain, monkeypatch):
    """With KRYLOV_SIZE lowered to every grid, the corrector and the lifts'
    solves start on the sector watch's factors and take GMRES steps: the
    same states (q to 1e-10 of its size), forces and energy gaps, and fewer
    Jacobians assembled by Newton than with plain LU steps."""
    calls = _counted(monkeypatch)
    again = follow(FIG2, 7, LIFTS, COARSE)
    lu_jacobians = len(calls)
    calls.clear()
    monkeypatch.setattr(pn, "KRYLOV_SIZE", 0)
    fast = follow(FIG2, 7, LIFTS, COARSE)
    assert fast.complete and len(calls) < lu_jacobians / 2
    for a, b, c in zip(plain.steps, again.steps, fast.steps):
        assert a.d_over_h == b.d_over_h == c.d_over_h
        assert np.abs(b.q - a.q).max() == 0.0             # the count changed nothing
        assert np.abs(c.q - a.q).max() < 1e-10 * np.abs(a.q).max()
        assert c.F_tilde == pytest.approx(a.F_tilde, rel=1e-10)
        assert c.energy_gap == pytest.approx(a.energy_gap, rel=1e-4, abs=1e-9)
        assert c.sector_lowest == pytest.approx(a.sector_lowest, rel=1e-6)


def test_the_energy_balance_on_nearby_factors_is_the_one_on_the_states_own(plain, monkeypatch):
    """energy_balance(near=factors of J - SHIFT M): the tangent by GMRES on
    J, q_-+ by GMRES steps on them; dE/d delta and D as on J's own LU."""
    s = plain.steps[0]
    disc = plain.grid(s)
    J = jacobian(disc, s.q, s.d_over_h)
    own = energy_balance(disc, s.q, s.d_over_h, J=J)
    monkeypatch.setattr(pn, "KRYLOV_SIZE", 0)
    near = shifted_factors(J, mass(disc, disc.basis, disc.unpack(s.q)), SHIFT)
    calls = _counted(monkeypatch)
    fast = energy_balance(disc, s.q, s.d_over_h, J=J, near=near)
    assert calls == []
    assert fast.slope == pytest.approx(own.slope, rel=1e-9)
    assert fast.dissipation == pytest.approx(own.dissipation, rel=1e-7, abs=1e-9)


def test_gmres_steps_are_for_large_grids_only():
    """krylov(disc): from KRYLOV_SIZE unknowns on (the default grids keep plain LU steps)."""
    from postbuckling.continuation import discretisation
    small = discretisation(FIG2, 7, Settings())
    large = discretisation(FIG2, 7, Settings(n_in=128, n_out=57, n_theta=40))
    assert small.size < pn.KRYLOV_SIZE <= large.size
    assert not pn.krylov(small) and pn.krylov(large)
