"""postbuckling.spectra: the Bloch spectra of wrinkled states and the verdict.

The claims of issue 19 on the Fig. 2 sheet, frictionless, at the default
grid (64, 24, 6; every state here meets its indicators): the 8-fold branch
is born unstable in the block that holds m* = 7 (j = 1) and restabilises by
d/h = 16.6 (the births of m* - 1, m*, m* + 1 in every block are README check
6, recomputed by tests/test_readme.py); the rotation's eigenvalue is the
angular aliasing and falls with n_theta; SLEPc finds scipy's eigenvalues;
the critical mode is a Bloch wave of its block.
"""
import numpy as np
import pytest

from basestates import Problem
from postbuckling import Settings, follow
from postbuckling.bloch import block
from postbuckling.spectra import BlockVerdict, spectrum, stable, verdicts

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
GRID = Settings().fixed()    # the default grid (64, 24, 6), not adapting


@pytest.fixture(scope="module")
def branch_8():
    return follow(FIG2, 8, [15.75, 16.6], GRID)


def _verdicts(branch, i, blocks=None):
    s = branch.steps[i]
    assert s.wrinkled and s.converged
    return verdicts(branch.grid(s), s.q, s.d_over_h, blocks=blocks)


def test_another_branch_is_born_unstable_where_m_star_lives_and_restabilises(branch_8):
    """(The verdicts of the branches m* - 1, m*, m* + 1 at birth, every block,
    are README check 6, recomputed by tests/test_readme.py.)"""
    onset = _verdicts(branch_8, 0, blocks=(1,))
    assert not stable(onset) and onset[0].j == 1
    assert onset[0].lowest < 0 and onset[0].harmonic == 7      # j = 1 holds 8 - 1
    later = _verdicts(branch_8, 1, blocks=(1,))
    assert stable(later) and later[0].harmonic == 7
    assert later[0].lowest > onset[0].lowest
    assert all(abs(b.imaginary) < 1e-6 for b in onset + later)


def test_the_rotation_eigenvalue_is_the_aliasing_and_falls_with_n_theta():
    rot = {}
    for n_theta in (4, 6):
        br = follow(FIG2, 7, [17.0], Settings(n_in=48, n_out=16, n_theta=n_theta,
                                               dealias=False).fixed())
        s = br.steps[0]
        rot[n_theta] = verdicts(br.grid(s), s.q, s.d_over_h, blocks=(0,))[0].rotation
    assert 1e-9 < abs(rot[4]) < 1e-4
    assert abs(rot[6]) < abs(rot[4]) / 10


def test_slepc_finds_the_same_eigenvalues(branch_8, slepc):
    s = branch_8.steps[0]
    disc = branch_8.grid(s)
    for j in (1,):
        b = block(disc, s.q, s.d_over_h, j)
        a = spectrum(b, 4, "scipy").values
        c = spectrum(b, 4, "slepc").values
        assert np.allclose(a, c, atol=1e-6), (j, a, c)


def test_spectrum_refuses_an_unknown_backend(branch_8):
    s = branch_8.steps[0]
    with pytest.raises(ValueError, match="backend = 'dense'"):
        spectrum(block(branch_8.grid(s), s.q, s.d_over_h, 1), 4, "dense")


def test_block_verdict_reads_its_sign():
    assert BlockVerdict(1, (0.1,), 0.1, 7, 0.0, None).stable
    assert not BlockVerdict(1, (-0.1,), -0.1, 7, 0.0, None).stable
    assert not BlockVerdict(1, (0.0,), 0.0, 7, 0.0, None).stable
    d = BlockVerdict(0, (0.2, 0.3), 0.2, 0, 1e-9, -1e-8).to_dict()
    assert d == {"j": 0, "lowest": 0.2, "harmonic": 0, "imaginary": 1e-9,
                 "rotation": -1e-8, "values": [0.2, 0.3], "mode_tails": None}


def test_the_mode_tails_are_its_last_chebyshev_rows_and_outermost_harmonics():
    """A mode built from known coefficients: W = 3 (T_0 + 0.1 T_{n-3} +
    1e-3 T_{n-2} + 1e-5 T_{n-1})(s) x (1 + 0.02 exp(i k_out phi)), k_out the
    outermost Fourier index of the period, and the Airy parts zero: the
    radial tail (the last two rows) is 1e-3 and the angular 0.02, each
    relative to the largest coefficient."""
    from types import SimpleNamespace
    from numpy.polynomial import chebyshev as npcheb
    from postbuckling.bloch import WaveDiscretisation
    from postbuckling.fvk import Fields
    from postbuckling.spectra import mode_tails
    wd = WaveDiscretisation(FIG2, 7, 12, 8, 6, j=2)
    wave = wd.basis.wave
    s = np.cos(np.pi * np.arange(wd.n_in)[::-1] / (wd.n_in - 1))          # the s nodes
    radial = 3 * npcheb.chebval(s, [1.0] + [0.0] * (wd.n_in - 4) + [0.1, 1e-3, 1e-5])
    k_out = wave.k.min()
    angular = 1 + 0.02 * np.exp(1j * k_out * wave.phi)
    W = radial[:, None] * angular[None, :]
    y = wd.pack(Fields(W, np.zeros((wd.n_in, wd.n_theta)), np.zeros((wd.n_out, wd.n_theta)),
                       np.zeros(wd.n_theta)))
    r, a = mode_tails(SimpleNamespace(disc=wd), y)
    assert r == pytest.approx(1e-3, rel=1e-9) and a == pytest.approx(0.02, rel=1e-9)


def test_the_mode_tails_fall_with_the_grid_that_resolves_them():
    """The lowest mode's tails (block 1 of the 7-fold state at 15.6 h) fall
    by more than 100 times with n_in 24 -> 40 (radial) and n_theta 4 -> 8
    (angular), each nearly untouched by the other direction's refinement."""
    def tails(n_in, n_theta):
        b = follow(FIG2, 7, [15.6], Settings(n_in=n_in, n_theta=n_theta, energy_tol=1.0,
                                             tail_tol=1.0).fixed())
        s = b.steps[-1]
        return verdicts(b.grid(s), s.q, s.d_over_h, blocks=(1,))[0].mode_tails
    (r0, a0), (r1, a1), (r2, a2) = tails(24, 4), tails(40, 4), tails(24, 8)
    assert r1 < 1e-2 * r0 and a2 < 1e-2 * a0
    assert 0.2 < a1 / a0 < 5 and 0.5 < r2 / r0 < 2


def test_the_critical_mode_is_a_bloch_wave_of_its_block():
    """On a circle the mode's w' (sampled, numpy's FFT: independent of the
    block's own basis) holds only the harmonics 8 k +- 1 of block j = 1, and
    the dominant one is the harmonic the verdict names (7)."""
    from postbuckling.spectra import critical_mode
    coarse = Settings(n_in=40, n_theta=4, energy_tol=1e-2, tail_tol=0.1).fixed()
    br = follow(FIG2, 8, [15.9], coarse)
    s = br.steps[0]
    mode = critical_mode(br.grid(s), s.q, s.d_over_h, 1)
    assert mode.value.real < 0 and mode.harmonic == 7
    theta = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    c = np.abs(np.fft.rfft(mode.on(theta)[mode.f.shape[0] // 2]))
    assert int(np.argmax(c)) == 7
    other = [n for n in range(c.size) if n % 8 not in (1, 7)]
    assert c[other].max() < 1e-10 * c.max()
    from postbuckling import plot
    ax = plot.bloch_mode(br.grid(s), s.q, mode)
    assert any(getattr(x, "get_gid", lambda: None)() == "mode" for x in ax.collections)
    assert "j = 1" in ax.get_title() and "harmonic 7" in ax.get_title()
