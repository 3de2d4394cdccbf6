"""postbuckling.refine: the transfer between grids and the resolution check."""
import numpy as np
import pytest

from basestates import Problem
from postbuckling import Settings, follow
from postbuckling.continuation import discretisation
from postbuckling.fvk import Discretisation, Fields
from postbuckling.refine import TOLERANCES, ResolutionCheck, finer, resolution_check, transfer

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


def test_transfer_is_exact_for_the_grid_interpolant():
    """A field that is a polynomial of degree < n in s times cosines of the
    sector's harmonics goes to the finer grid and back unchanged, and lands
    on the finer grid at its exact values."""
    coarse, fine = Discretisation(FIG2, 7, 12, 8, 3), Discretisation(FIG2, 7, 20, 11, 6)

    def field(disc, n):
        s = np.cos(np.pi * np.arange(n)[::-1] / (n - 1))[:, None]   # second-kind points
        phi = disc.basis.phi[None, :]
        return (1 + s - 2 * s ** 3) * (1 + 0.3 * np.cos(phi) - 0.2 * np.cos(2 * phi))

    def state(disc):
        R = 10 + 0.5 * np.cos(disc.basis.phi)
        return disc.pack(Fields(field(disc, disc.n_in), 2 * field(disc, disc.n_in),
                                field(disc, disc.n_out), R))
    up = transfer(coarse, state(coarse), fine)
    assert np.allclose(up, state(fine), atol=1e-12)
    assert np.allclose(transfer(fine, up, coarse), state(coarse), atol=1e-12)
    with pytest.raises(ValueError, match="same problem, the target's m = 8 a divisor of m"):
        transfer(coarse, state(coarse), Discretisation(FIG2, 8, 20, 11, 6))
    # turned by pi / m: cos(k m theta) -> cos(k m theta + k pi), the odd harmonics flip
    def turned(disc):
        s = np.cos(np.pi * np.arange(disc.n_in)[::-1] / (disc.n_in - 1))[:, None]
        so = np.cos(np.pi * np.arange(disc.n_out)[::-1] / (disc.n_out - 1))[:, None]
        phi = disc.basis.phi[None, :]
        g = 1 - 0.3 * np.cos(phi) - 0.2 * np.cos(2 * phi)
        return disc.pack(Fields((1 + s - 2 * s ** 3) * g, 2 * (1 + s - 2 * s ** 3) * g,
                                (1 + so - 2 * so ** 3) * g, 10 - 0.5 * np.cos(disc.basis.phi)))
    assert np.allclose(transfer(coarse, state(coarse), fine, rotate=True), turned(fine),
                       atol=1e-12)


def test_the_resolution_check_falls_with_the_radial_resolution():
    """The same wrinkled state (m = 7, d/h = 15.8) checked at n_in = 40 and
    56: F~'s change against the finer grid falls (spectral convergence)."""
    changes = []
    for n in (40, 56):
        s = Settings(n_in=n, n_theta=3).fixed()
        b = follow(FIG2, 7, [15.8], s)
        c = resolution_check(discretisation(FIG2, 7, s), b.steps[-1].q, 15.8, s)
        assert c.solved and (c.n_in, c.n_theta) == (3 * n // 2, 7)
        changes.append(c.force_change)
    assert changes[1] < 0.3 * changes[0], changes


def test_a_check_that_cannot_re_solve_fails_every_measure():
    c = ResolutionCheck(96, 36, 10, False)
    assert [name for name, *_ in c.failed()] == ["force_change", "amplitude_change",
                                                 "R_max_change"]
    ok = ResolutionCheck(96, 36, 10, True, 5e-5, 5e-4, 5e-5)
    assert ok.failed() == [] and ResolutionCheck(96, 36, 10, True, 2e-4, 0, 0).failed()
    assert ResolutionCheck(96, 36, 10, True, *TOLERANCES.values()).failed() == []   # <= tol


def test_finer_stays_within_the_settings_limits():
    from postbuckling.settings import LIMITS
    top = LIMITS["n_theta"][1]
    f = finer(Discretisation(FIG2, 7, 150, 90, top - 2))
    assert (f.n_in, f.n_out, f.n_theta) == (LIMITS["n_in"][1], LIMITS["n_out"][1], top)
    assert (LIMITS["n_in"][1], LIMITS["n_out"][1], top) == (160, 96, 64)
    for form in (True, False):                      # the angular form is kept
        assert finer(Discretisation(FIG2, 7, 40, 16, 4, form)).dealias is form


def test_the_check_measures_what_an_independent_fine_branch_gives():
    """The re-solve on the finer grid is the state a branch followed on that
    grid reaches at the same lift: the check's three changes equal those of
    the two branches' steps (F~, a and R_max as the steps report them)."""
    s = Settings(n_in=40, n_theta=3).fixed()
    coarse = follow(FIG2, 7, [15.8], s).steps[-1]
    c = resolution_check(discretisation(FIG2, 7, s), coarse.q, 15.8, s)
    assert (type(c.n_in), type(c.n_out), type(c.n_theta)) == (int, int, int)
    fine = follow(FIG2, 7, [15.8], Settings(n_in=c.n_in, n_out=c.n_out,
                                            n_theta=c.n_theta).fixed()).steps[-1]
    assert c.force_change == pytest.approx(abs(fine.F_tilde / coarse.F_tilde - 1), rel=1e-4)
    assert c.amplitude_change == pytest.approx(
        abs(fine.amplitude_over_h - coarse.amplitude_over_h) / coarse.amplitude_over_h,
        rel=1e-3)
    assert c.R_max_change == pytest.approx(
        abs(fine.R_max_over_lg / coarse.R_max_over_lg - 1), rel=1e-3)
    assert c.to_dict() == {"n_in": c.n_in, "n_out": c.n_out, "n_theta": c.n_theta,
                           "solved": True, "force_change": c.force_change,
                           "amplitude_change": c.amplitude_change,
                           "R_max_change": c.R_max_change}


def test_a_re_solve_that_fails_is_a_failed_check(monkeypatch):
    import postbuckling.refine as refine
    from pathfollow import NewtonError

    def fails(*args, **kwargs):
        raise NewtonError("mocked: no state on the finer grid")
    disc = Discretisation(FIG2, 7, 40, 24, 3)
    monkeypatch.setattr(refine, "solve", fails)
    c = refine.resolution_check(disc, np.zeros(disc.size), 15.8, Settings(n_in=40, n_theta=3))
    assert c == ResolutionCheck(60, 36, 7, False) and len(c.failed()) == 3
