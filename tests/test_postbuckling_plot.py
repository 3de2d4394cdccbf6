"""postbuckling.plot: each function returns Axes with the expected artists,
drawn from one coarse m = 7 branch (computed once, a few seconds)."""
import io

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.collections import QuadMesh  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from basestates import Problem  # noqa: E402
from postbuckling import Settings, follow, plot  # noqa: E402
from postbuckling.continuation import discretisation  # noqa: E402
from postbuckling.observables import contact_line, sample, stresses  # noqa: E402

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
COARSE = Settings(n_in=40, n_out=16, n_theta=4).fixed()
M = 7
PER = 12                                   # angular grid points per wavelength in the tests


@pytest.fixture(scope="module")
def branch():
    b = follow(FIG2, M, (15.0, 16.0, 17.0), COARSE)
    assert b.complete and b.d_w_over_h is not None
    return b


@pytest.fixture(scope="module")
def state(branch):
    """(disc, the last step): wrinkled."""
    step = branch.steps[-1]
    assert step.wrinkled
    return discretisation(FIG2, M, COARSE), step


def by_gid(artists, gid):
    found = [a for a in artists if a.get_gid() == gid]
    assert len(found) == 1, f"expected one artist {gid!r}, got {len(found)}"
    return found[0]


def renders(ax):
    ax.figure.savefig(io.BytesIO(), format="png", dpi=30)


def mesh_arrays(mesh):
    """(x, y, values) of a QuadMesh, each (n_radii, n_theta)."""
    xy = mesh.get_coordinates()
    return xy[..., 0], xy[..., 1], np.ma.getdata(mesh.get_array()).reshape(xy.shape[:2])


def test_branch_curves(branch):
    ax_a, ax_f = plot.branch_curves(branch, linear_d_w=15.37)
    assert ax_a.figure is ax_f.figure and isinstance(ax_a.figure, Figure)
    d = branch.column("d_over_h")
    for ax, gid, key in ((ax_a, "amplitude", "amplitude_over_h"),
                         (ax_a, "peak_to_peak", "peak_to_peak_over_h"),
                         (ax_f, "force", "F_tilde"),
                         (ax_f, "force_axisymmetric", "F_axisymmetric")):
        line = by_gid(ax.lines, gid)
        np.testing.assert_array_equal(line.get_xdata(), d)
        np.testing.assert_array_equal(line.get_ydata(), branch.column(key))
    assert by_gid(ax_a.lines, "peak_to_peak").get_linestyle() == "--"
    law = by_gid(ax_a.lines, "sqrt_law")
    x, y = law.get_xdata(), law.get_ydata()
    np.testing.assert_allclose(y, branch.amplitude_coefficient * np.sqrt(x - branch.d_w_over_h))
    for ax in (ax_a, ax_f):
        assert by_gid(ax.lines, "d_w").get_xdata()[0] == branch.d_w_over_h
        linear = by_gid(ax.lines, "linear_d_w")
        assert linear.get_xdata()[0] == 15.37
        assert linear.get_linestyle() != by_gid(ax.lines, "d_w").get_linestyle()
        assert all(np.all(np.isfinite(line.get_ydata())) for line in ax.lines)
    renders(ax_a)


def test_branch_curves_on_given_axes_without_linear_threshold(branch):
    fig = Figure()
    given = fig.subplots(1, 2)
    axes = plot.branch_curves(branch, axes=given)
    assert axes[0] is given[0] and axes[1] is given[1]
    assert not [line for line in axes[0].lines if line.get_gid() == "linear_d_w"]


def test_top_view_covers_the_disk(state):
    disc, step = state
    ax = plot.top_view(disc, step.q, n_r=30, n_theta=PER * M + 1)
    assert isinstance(ax.figure, Figure)
    mesh = by_gid(ax.collections, "w")
    assert isinstance(mesh, QuadMesh)
    assert mesh.colorbar.ax.get_ylabel() == r"$w / h$"
    assert ax.get_aspect() == 1.0
    x, y, w = mesh_arrays(mesh)
    assert np.all(np.isfinite(w)) and np.all(np.isfinite(x)) and np.all(np.isfinite(y))
    r, theta = np.hypot(x, y), np.arctan2(y, x)
    # the whole disk: every direction, out to 1.15 max R; w = d/h at the centre, 0 outside
    assert np.ptp(theta) == pytest.approx(2 * np.pi, rel=1e-3)
    np.testing.assert_allclose(r[-1], 1.15 * step.R_max_over_lg)
    np.testing.assert_allclose(w[0], step.d_over_h, rtol=1e-8)
    R = contact_line(disc, step.q, theta[-1])
    outside = r > R * (1 + 1e-12)
    assert np.any(outside) and np.all(w[outside] == 0.0) and np.all(w[~outside] >= -1e-12)
    # the drawn values are the state's W, and they repeat under a rotation by 2 pi / m
    np.testing.assert_allclose(w, sample(disc, step.q, r, theta), atol=1e-9)
    np.testing.assert_allclose(w[:, PER:], w[:, :-PER], atol=1e-9)
    np.testing.assert_allclose(r[:, PER:], r[:, :-PER], atol=1e-9)
    assert np.ptp(w[len(w) // 2]) > 0                        # not axisymmetric
    renders(ax)


def test_contact_line_through_the_detachment_points(state):
    disc, step = state
    R = contact_line(disc, step.q, step.theta)
    np.testing.assert_allclose(R, step.R_over_lg, rtol=1e-12)
    ax = plot.top_view(disc, step.q, n_r=10, n_theta=PER * M + 1)
    line = by_gid(ax.lines, "contact_line")
    radius = np.hypot(line.get_xdata(), line.get_ydata())
    assert np.all(np.isfinite(radius))
    assert 0.99 * step.R_min_over_lg < radius.min() < radius.max() < 1.01 * step.R_max_over_lg


def test_surface_view(state):
    disc, step = state
    ax = plot.surface_view(disc, step.q, n_r=12, n_theta=PER * M + 1)
    assert ax.name == "3d"
    surf = by_gid(ax.collections, "w")
    assert type(surf).__name__ == "Poly3DCollection"
    assert by_gid(ax.lines, "contact_line") is not None
    assert ax.get_zlabel() == r"$w / h$"
    zlo, zhi = ax.get_zlim()
    assert zlo <= 0.0 and zhi >= 0.99 * step.d_over_h
    renders(ax)
    with pytest.raises(ValueError, match="3-D"):
        plot.surface_view(disc, step.q, ax=Figure().add_subplot())


def test_hoop_stress_map(state):
    disc, step = state
    ax = plot.hoop_stress_map(disc, step.q, n_r=24, n_theta=PER * M + 1)
    mesh = by_gid(ax.collections, "sigma_tt")
    assert isinstance(mesh, QuadMesh)
    norm = mesh.norm
    assert isinstance(norm, TwoSlopeNorm) and norm.vcenter == 0.0
    assert norm.vmin < 0 < norm.vmax                          # compression and tension
    assert "sigma_{\\theta\\theta}" in mesh.colorbar.ax.get_ylabel()
    assert by_gid(ax.lines, "contact_line") is not None
    x, y, sig = mesh_arrays(mesh)
    assert np.all(np.isfinite(sig))
    r = np.hypot(x, y)
    np.testing.assert_allclose(r[0], FIG2.x0)                 # both patches: x0 .. A
    np.testing.assert_allclose(r[-1], FIG2.A)
    np.testing.assert_allclose(sig[:, PER:], sig[:, :-PER], atol=1e-9 * np.abs(sig).max())
    renders(ax)


def test_hoop_stress_is_the_nodal_stress(state):
    """The map interpolates sigma_tt of observables.stresses: exact at the nodes."""
    disc, step = state
    f = disc.unpack(step.q)
    inner, outer = disc.patches(f.R)
    field = plot._hoop_field(disc, step.q)
    for patch, phi in ((inner, f.phi_in), (outer, f.phi_out)):
        tt = stresses(patch, phi)["tt"]
        theta = np.broadcast_to(disc.basis.points, patch.x.shape)
        inside = slice(1, -1)                                 # the interface belongs to both
        got = sample(disc, field, patch.x[inside], theta[inside], field="phi")
        np.testing.assert_allclose(got, tt[inside], atol=1e-8 * np.abs(tt).max())


def test_bloch_curves_draw_every_block_and_the_secondary_bifurcations():
    from postbuckling.secondary import BranchStability, Secondary, StepStability
    from postbuckling.spectra import BlockVerdict

    def step(d, lows, wrinkled=True):
        return StepStability(d, wrinkled, tuple(BlockVerdict(j, (x,), x, 7, 0.0, None)
                                                for j, x in enumerate(lows)))
    rec = BranchStability(6, "scipy", (step(15.0, (0.1, -0.1), False), step(16.0, (0.2, -0.05)),
                                       step(17.0, (0.3, 0.05))),
                          (Secondary(16.5, (16.0, 17.0), 1, 7, "regains", True, False),))
    ax = plot.bloch_curves(rec, m=8)
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("j = ")]
    assert [ln.get_label() for ln in lines] == ["j = 0", "j = 1"]
    assert list(lines[1].get_ydata()) == [-0.1, -0.05, 0.05]
    vertical = [ln for ln in ax.get_lines() if list(ln.get_xdata()) == [16.5, 16.5]]
    assert len(vertical) == 1 and "m = 8" in ax.get_title()
