"""The base-state result: profiles, continuity at R, SI conversion."""
import math

import numpy as np
import pytest

from basestates import Problem, Sheet, contact, solve


def test_stresses_continuous_across_detachment():
    p = Problem(nu=0.47, x0=0.3, A=40.0, tau=0.9)
    s = solve(p, 12.0)
    prof = s.profile()
    inner = s.lifted([s.X])
    srr, stt = contact.stresses(p, s.X, s.sigma_rr_X, [s.X])
    assert abs(inner["sigma_rr"][0] - srr[0]) < 1e-12 * abs(srr[0])
    assert abs(inner["sigma_tt"][0] - stt[0]) < 1e-8 * abs(stt[0])   # the Robin row
    srr_edge = prof.sigma_rr[-1]
    assert abs(srr_edge) < 1e-10                     # free edge sigma_rr(a) = 0
    assert np.all(prof.u_r[prof.region == 1] < 0)   # inward slip everywhere (complete slip)


def test_frictionless_hoop_compression_at_contact_line():
    s = solve(Problem(nu=0.47, x0=0.3), 16.0)
    out = s.summary()
    assert out["sigma_rr_R"] > 0 and math.isclose(out["sigma_tt_R"], -out["sigma_rr_R"], rel_tol=1e-9)


def test_si_conversion_fig4_case():
    sheet = Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=0.0)
    s = solve(sheet.problem(), 4.66e-3 / 0.27e-3)
    si = s.to_si(sheet)
    assert math.isclose(si["R"], s.X * sheet.l_g) and math.isclose(si["d"], 4.66e-3)
    assert math.isclose(si["F"], s.F * 1127 * 9.81 * 0.27e-3 * sheet.l_g ** 2)
    assert si["profile"]["r"][-1] == pytest.approx(0.104, rel=1e-12)   # to the sheet edge
    # the lift force is a fraction of the sheet's weight (Fig. 2: F / Mg < 1)
    weight = 1127 * 9.81 * 0.27e-3 * math.pi * 0.104 ** 2
    assert 0 < si["F"] < weight


def test_profile_and_state_are_read_only():
    import pytest
    s = solve(Problem(nu=0.47, x0=0.3), 4.0)
    prof = s.profile()
    for arr in (s.W, s.Psi, prof.x, prof.sigma_tt, prof.region):
        with pytest.raises(ValueError):
            arr[0] = 1.0
    d = prof.to_dict()
    assert set(d) == {"x", "W", "slope", "curvature", "sigma_rr", "sigma_tt", "u_r", "region"}


def test_base_state_is_base_fields():
    """BaseState and stability.Profile share one field protocol."""
    from stability import BaseFields, Profile
    s = solve(Problem(nu=0.47, x0=0.3, A=40.0), 4.0)
    assert isinstance(s, BaseFields) and isinstance(Profile([0.3, 1.0], 1.0, -1.0), BaseFields)
    assert (s.x_in, s.x_out, s.nu, s.A) == (0.3, s.X, 0.47, 40.0)
    f = s.sample(s.x)
    np.testing.assert_allclose(f["sigma_rr"], s.lifted(s.x)["sigma_rr"])
