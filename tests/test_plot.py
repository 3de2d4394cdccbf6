"""stability.plot: each function returns a Figure with the expected artists,
on small synthetic data; the ``map`` subcommand writes a non-empty PNG."""
from types import SimpleNamespace

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.collections import QuadMesh  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import basestates as bs  # noqa: E402
from basestates import paper as reference  # noqa: E402
from basestates import chebyshev as cheb  # noqa: E402
from stability import plot  # noqa: E402


def gids(ax):
    return {a.get_gid() for a in ax.get_children() if a.get_gid()}


def test_stability_map_artists(synthetic_map):
    deltas, modes, lam = synthetic_map
    fig = plot.stability_map(deltas, modes, lam)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    meshes = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(meshes) == 1
    norm = meshes[0].norm
    assert norm.vcenter == 0.0 and norm.vmin < 0 < norm.vmax   # diverging, centred at 0
    g = gids(ax)
    assert {"lambda_min", "neutral", "neutral_points", "m_star"} <= g
    star = next(l for l in ax.lines if l.get_gid() == "m_star")
    assert star.get_xdata()[0] == 7 and star.get_ydata()[0] == pytest.approx(17.0)
    assert len(fig.axes) == 2                                 # the colour bar
    with pytest.raises(ValueError):
        plot.stability_map(deltas, modes, lam[:, :-1])


def test_stability_map_on_given_axes_and_all_stable():
    fig0 = Figure()
    ax = fig0.add_subplot()
    deltas = np.linspace(1, 2, 3)
    fig = plot.stability_map(deltas, [5, 6], np.ones((3, 2)), ax=ax, colorbar=False)
    assert fig is fig0
    assert "m_star" not in gids(ax) and "neutral" not in gids(ax)


def test_friction_curves_artists():
    tau = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    m = np.array([7, 7, 8, 8, 9])
    dw = np.array([16.8, 18.5, None, 22.0, 24.1], dtype=object)
    fig = plot.friction_curves(tau, m, dw)
    assert isinstance(fig, Figure)
    a1, a2 = fig.axes
    assert {"data_m", "paper_m"} <= gids(a1)
    assert {"data_dw", "paper_dw"} <= gids(a2)
    paper_m = next(l for l in a1.lines if l.get_gid() == "paper_m")
    x, y = paper_m.get_data()
    np.testing.assert_allclose(y, reference.M0 * (1 + reference.C * x))
    paper_dw = next(l for l in a2.lines if l.get_gid() == "paper_dw")
    x, y = paper_dw.get_data()
    np.testing.assert_allclose(y, reference.D_W0_OVER_H * (1 + reference.C * x) ** 2)
    fit = SimpleNamespace(c=0.1, c_low=0.08, c_high=0.12, m0=7.2, d_w0_over_h=16.8)
    fig = plot.friction_curves(tau, m, dw, fit=fit, m_continuous=m + 0.2)
    a1, a2 = fig.axes
    assert {"fit_m", "fit_band_m", "data_m_continuous"} <= gids(a1)
    assert {"fit_dw", "fit_band_dw"} <= gids(a2)
    fit_dw = next(l for l in a2.lines if l.get_gid() == "fit_dw")
    x, y = fit_dw.get_data()
    np.testing.assert_allclose(y, 16.8 * (1 + 0.1 * x) ** 2)
    with pytest.raises(ValueError):
        plot.friction_curves(tau, m[:-1], dw)


def test_dw_vs_m2_and_m_vs_size():
    m = np.array([6, 7, 8, 9])
    dw = 0.34 * m ** 2
    fig = plot.dw_vs_m2(m, dw, tau=[0, 0.5, 1, 2])
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert {"data", "paper", "fit"} <= gids(ax)
    paper = next(l for l in ax.lines if l.get_gid() == "paper")
    x, y = paper.get_data()
    np.testing.assert_allclose(y, reference.K * x ** 2)
    assert "0.340" in next(l for l in ax.lines if l.get_gid() == "fit").get_label()

    fig = plot.m_vs_size([10, 20, 50, 100], [5, 6, 7, 7])
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    assert {"data_m", "paper_m0", "paper_boundary"} <= gids(ax)
    assert ax.get_xscale() == "log"
    fig = plot.m_vs_size([10, 20, 50, 100], [5, 6, 7, 7], d_w_over_h=[14, 15, 16, 16.5])
    assert len(fig.axes) == 2 and {"data_dw", "paper_dw0"} <= gids(fig.axes[1])


def fake_result(m=7, N=24):
    """A ThresholdResult look-alike on a real (cheap) base state, f a bump."""
    state = bs.solve(bs.Problem(nu=0.47, x0=0.3), 3.0, N=48)
    x = cheb.to_interval(cheb.nodes(N), state.problem.x0, state.X)
    xi = (x - x[0]) / (x[-1] - x[0])
    f = (xi * (1 - xi)) ** 2
    f /= f.max()
    pair = SimpleNamespace(m=m, x=x, f=f, phi=None, value=0.0)
    return SimpleNamespace(eigenpair=pair, base_state=state, m=m), state


def test_wrinkle_mode_artists():
    result, state = fake_result()
    fig = plot.wrinkle_mode(result, n_r=40, n_theta=91)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    meshes = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(meshes) == 1
    w = np.asarray(meshes[0].get_array())
    assert w.max() == pytest.approx(state.delta, rel=0.05)   # the indenter at d/h
    assert w.min() >= 0.0                                     # clipped at the plane
    assert {"w", "detachment", "indenter"} <= gids(ax)
    circle = next(l for l in ax.lines if l.get_gid() == "detachment")
    r = np.hypot(*circle.get_data())
    np.testing.assert_allclose(r, state.X)
    assert ax.get_aspect() == 1.0


def test_stress_profile_artists():
    state = bs.solve(bs.Problem(nu=0.47, x0=0.3), 3.0, N=48)
    fig = plot.stress_profile(state, label="sliding")
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert {"sigma_rr", "sigma_tt", "contact"} <= gids(ax)
    srr = next(l for l in ax.lines if l.get_gid() == "sigma_rr")
    x = srr.get_xdata()
    assert x.max() > 1.0 and x.min() < 0.1                    # lifted and contact region
    clamped = bs.solve(bs.Problem(nu=0.47, x0=0.3, outer="clamped"), 3.0, N=48)
    fig2 = plot.stress_profile(clamped, ax=ax, label="clamped", linestyle="--")
    assert fig2 is fig
    assert sum(p.get_gid() == "contact" for p in ax.patches) == 1   # shaded once
    assert len([l for l in ax.lines if l.get_gid() == "sigma_tt"]) == 2


def test_no_pyplot_figures_left_open(synthetic_map):
    import sys
    deltas, modes, lam = synthetic_map
    plot.stability_map(deltas, modes, lam)
    if "matplotlib.pyplot" in sys.modules:
        assert sys.modules["matplotlib.pyplot"].get_fignums() == []
