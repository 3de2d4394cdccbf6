"""postbuckling.spectra: the Bloch spectra of wrinkled states and the verdict.

The claims of issue 19 on the Fig. 2 sheet, frictionless, at a coarse grid
(n_in, n_out, n_theta = 48, 16, 4; the onset lifts there: d_w(7) = 15.374,
d_w(8) = 15.676): the branch of m* = 7 is born stable against every block;
the 8-fold branch is born unstable in the blocks that hold the harmonics 7
and 6 (j = 1, 2) and restabilises further up; the rotation's eigenvalue is
the angular aliasing and falls with n_theta.
"""
import numpy as np
import pytest

from basestates import Problem
from postbuckling import Settings, follow
from postbuckling.bloch import block
from postbuckling.spectra import BlockVerdict, spectrum, stable, verdicts

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
COARSE = Settings()          # the defaults (64, 24, 6): every state here meets the indicators


@pytest.fixture(scope="module")
def branch_8():
    return follow(FIG2, 8, [15.75, 16.6], COARSE)


def _verdicts(branch, i, blocks=None):
    s = branch.steps[i]
    assert s.wrinkled and s.converged
    return verdicts(branch.grid(s), s.q, s.d_over_h, blocks=blocks)


def test_the_branch_of_m_star_is_born_stable_against_every_block():
    br = follow(FIG2, 7, [15.45], COARSE)
    v = _verdicts(br, 0)
    assert [b.j for b in v] == [0, 1, 2, 3]
    assert stable(v)
    assert [b.harmonic for b in v] == [7, 6, 5, 4]       # each block's softest harmonic
    assert all(abs(b.imaginary) < 1e-6 for b in v)
    assert v[0].rotation is not None and abs(v[0].rotation) < 1e-6
    assert all(b.rotation is None for b in v[1:])


def test_another_branch_is_born_unstable_where_m_star_lives_and_restabilises(branch_8):
    onset = _verdicts(branch_8, 0, blocks=(1, 2, 3))
    assert not stable(onset) and [b.j for b in onset] == [1, 2, 3]
    assert onset[0].lowest < 0 and onset[0].harmonic == 7      # j = 1 holds 8 - 1
    assert onset[1].lowest < 0 and onset[1].harmonic == 6      # j = 2 holds 8 - 2
    assert onset[2].lowest > 0
    later = _verdicts(branch_8, 1, blocks=(1, 2))
    assert stable(later) and later[0].harmonic == 7
    assert later[0].lowest > onset[0].lowest


def test_the_rotation_eigenvalue_is_the_aliasing_and_falls_with_n_theta():
    rot = {}
    for n_theta in (4, 6):
        br = follow(FIG2, 7, [17.0], Settings(n_in=48, n_out=16, n_theta=n_theta))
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
                 "rotation": -1e-8, "values": [0.2, 0.3]}


def test_the_critical_mode_is_a_bloch_wave_of_its_block():
    """On a circle the mode's w' (sampled, numpy's FFT: independent of the
    block's own basis) holds only the harmonics 8 k +- 1 of block j = 1, and
    the dominant one is the harmonic the verdict names (7)."""
    from postbuckling.spectra import critical_mode
    coarse = Settings(n_in=40, n_theta=4, energy_tol=1e-2, tail_tol=0.1)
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
