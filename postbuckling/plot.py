"""Figures of the postbuckled sheet (presentation only; matplotlib, no pyplot).

Every function takes results (a :class:`~postbuckling.branch.Branch`, or a
discretisation and one state's unknowns ``q``), an optional ``ax`` and
returns the Axes it drew on; without ``ax`` a new
:class:`matplotlib.figure.Figure` is created (never through pyplot, so the
module works with any backend, Agg included; ``ax.figure.savefig(path)``
writes the file).  matplotlib is imported inside the functions only.

The maps cover the whole disk: a state of the m-fold sector is extended to
all m sectors by its symmetry (:func:`postbuckling.observables.sample`
accepts any theta).  One helper, :func:`_disk_grid`, builds the polar grid
of every view; its radial lines are mapped so that the detachment line
r = R(theta) is a grid line, so the contact line stays sharp.

Units (docs/derivation.md section 1): x, y in l_g, w in h, stresses in
B / (h l_g^2), the force in rho g h l_g^2.
"""
from __future__ import annotations

import numpy as np

from .fvk import Discretisation, Fields
from .observables import contact_extremes, contact_line, flat_stresses, sample, stresses

__all__ = ["branch_curves", "top_view", "surface_view", "hoop_stress_map", "bloch_curves",
           "bloch_mode"]

#: angular grid points per wavelength 2 pi / m of the maps (default)
PER_WAVELENGTH = 48


# --------------------------------------------------------------------------- helpers

def _new_axes(figsize, ncols=1, **subplot_kw):
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, layout="constrained")
    axes = [fig.add_subplot(1, ncols, i + 1, **subplot_kw) for i in range(ncols)]
    return axes if ncols > 1 else axes[0]


def _disk_grid(disc: Discretisation, q, n_r: int, n_theta, r_min: float = 0.0,
               r_max: float | None = None):
    """The polar grid of the whole disk, fitted to the detachment line.

    theta: ``n_theta`` points on [0, 2 pi] (default PER_WAVELENGTH m + 1, so
    that rotating by 2 pi / m maps the grid onto itself); radii: ``n_r``
    points on [r_min, R(theta)] and, when ``r_max`` is given, n_r // 2 more
    on (R(theta), max(r_max, R(theta))].

    Returns
    -------
    x, y, r, theta : arrays (n_radii, n_theta);  R : R(theta), (n_theta,)
    """
    n_theta = PER_WAVELENGTH * disc.m + 1 if n_theta is None else int(n_theta)
    theta = np.linspace(0.0, 2 * np.pi, n_theta)
    R = contact_line(disc, q, theta)
    r = r_min + (R - r_min) * np.linspace(0.0, 1.0, int(n_r))[:, None]
    if r_max is not None:
        t = np.linspace(0.0, 1.0, max(2, int(n_r) // 2 + 1))[1:, None]
        r = np.vstack([r, R + (np.maximum(r_max, R) - R) * t])
    theta = np.broadcast_to(theta, r.shape)
    return r * np.cos(theta), r * np.sin(theta), r, theta, R


def _draw_contact_line(ax, theta, R, color):
    """The detachment line r = R(theta) (gid 'contact_line'); on a 3-D Axes at w = 0."""
    return ax.plot(R * np.cos(theta), R * np.sin(theta), "--", color=color, lw=0.9,
                   gid="contact_line", label=r"contact line $R(\theta)$")[0]


def _finish_map(ax, mesh, label, colorbar, title, ticks=None):
    if colorbar:
        ax.figure.colorbar(mesh, ax=ax, shrink=0.85, ticks=ticks).set_label(label)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x / \ell_g$")
    ax.set_ylabel(r"$y / \ell_g$")
    ax.set_title(title, fontsize="medium")
    return ax


def _title(disc, q, what):
    W = disc.unpack(q).W
    return rf"{what}, $m = {disc.m}$, $d/h = {float(np.mean(W[0])):.4g}$"


# --------------------------------------------------------------------------- branch

def branch_curves(branch, axes=None, *, linear_d_w=None, sqrt_law=True):
    """Wrinkle amplitude and lift force against the lift d / h.

    Parameters
    ----------
    branch : Branch        from :func:`postbuckling.follow`
    axes : pair of Axes    (amplitude panel, force panel); None: a new figure
    linear_d_w : float     the linear threshold d_w(m) / h of the stability
                           toolkit, marked by a dotted vertical line
                           (gid ``'linear_d_w'``); None: not drawn
    sqrt_law : bool        draw a = C (d/h - d_w/h)^(1/2) with the branch's
                           fitted C (gid ``'sqrt_law'``), when it has one

    Returns
    -------
    (ax_amplitude, ax_force)

    Notes
    -----
    Lines (gids): ``'amplitude'`` (the cos(m theta) coefficient of w/h),
    ``'peak_to_peak'`` (dashed), ``'force'`` (the branch's F~) and
    ``'force_axisymmetric'`` (the axisymmetric F~ at the same lifts, the
    reference); the bifurcation d_w of the branch is a solid vertical line
    (gid ``'d_w'``) in both panels.
    """
    if axes is None:
        axes = _new_axes((9.6, 3.8), 2)
    ax_a, ax_f = axes
    d = branch.column("d_over_h")
    ax_a.plot(d, branch.column("amplitude_over_h"), "o-", ms=4, color="C0",
              gid="amplitude", label=r"$a/h$: $\cos m\theta$ coefficient")
    ax_a.plot(d, branch.column("peak_to_peak_over_h"), "s--", ms=3, mfc="none", color="C0",
              gid="peak_to_peak", label="peak to peak / h")
    ax_f.plot(d, branch.column("F_axisymmetric"), "-", color="k", lw=0.8,
              gid="force_axisymmetric", label="axisymmetric")
    ax_f.plot(d, branch.column("F_tilde"), "o-", ms=4, color="C3", gid="force",
              label=f"$m = {branch.m}$ branch")
    d_w, C = branch.d_w_over_h, branch.amplitude_coefficient
    if sqrt_law and d_w is not None and C is not None and d.size and d.max() > d_w:
        dd = np.linspace(d_w, d.max(), 100)
        ax_a.plot(dd, C * np.sqrt(dd - d_w), ":", color="0.3", gid="sqrt_law",
                  label=rf"${C:.3g}\,(d/h - d_w/h)^{{1/2}}$")
    for ax in (ax_a, ax_f):
        if d_w is not None:
            ax.axvline(d_w, color="0.5", lw=0.8, gid="d_w", label=rf"$d_w/h = {d_w:.4g}$")
        if linear_d_w is not None:
            ax.axvline(linear_d_w, color="C2", ls=":", lw=1.2, gid="linear_d_w",
                       label=rf"linear $d_w/h = {linear_d_w:.4g}$")
        ax.set_xlabel(r"$d/h$")
        ax.legend(fontsize="small")
    ax_a.set_ylabel(r"wrinkle amplitude / $h$")
    ax_f.set_ylabel(r"$F/(\rho g h \ell_g^2)$")
    kind = {True: "supercritical", False: "subcritical", None: "no bifurcation"}
    ax_a.set_title(f"(a) amplitude, m = {branch.m} ({kind[branch.supercritical]})",
                   fontsize="medium")
    ax_f.set_title("(b) lift force", fontsize="medium")
    return ax_a, ax_f


# --------------------------------------------------------------------------- maps

def top_view(disc: Discretisation, q, ax=None, n_r: int = 60, n_theta=None, *,
             r_max=None, cmap="viridis", colorbar=True):
    """Colour map of w / h over the whole disk, seen from above (Fig. 1 e).

    Parameters
    ----------
    disc : Discretisation   of the state (``Branch.grid(step)``: its own grid)
    q : array               the state's unknowns (``Step.q``)
    ax : Axes               None: a new figure
    n_r : int               radial grid points inside R(theta) (n_r // 2 beyond it)
    n_theta : int           angular grid points on [0, 2 pi] (default 48 m + 1)
    r_max : float           the map extends to r_max in l_g (default 1.15 max R);
                            w = 0 beyond R(theta), on the plane
    cmap, colorbar          colour map; draw a colour bar labelled "w / h"

    Returns
    -------
    Axes: a QuadMesh (gid ``'w'``, Gouraud shading) and the contact line
    (gid ``'contact_line'``).
    """
    ax = _new_axes((5.0, 4.3)) if ax is None else ax
    R_max = contact_extremes(disc, q)[1]
    x, y, r, theta, R = _disk_grid(disc, q, n_r, n_theta, 0.0,
                                   1.15 * R_max if r_max is None else r_max)
    W = sample(disc, q, r, theta)
    mesh = ax.pcolormesh(x, y, W, cmap=cmap, shading="gouraud", gid="w")
    _draw_contact_line(ax, theta[0], R, "w")
    return _finish_map(ax, mesh, r"$w / h$", colorbar, _title(disc, q, "deflection"))


def surface_view(disc: Discretisation, q, ax=None, n_r: int = 40, n_theta=None, *,
                 cmap="viridis"):
    """A 3-D view of w / h over the lifted region r < R(theta) (Fig. 1 e).

    Parameters
    ----------
    disc, q                 the state (as for :func:`top_view`)
    ax : Axes3D             a 3-D Axes (``projection='3d'``); None: a new figure
    n_r, n_theta            the grid (as for :func:`top_view`)

    Returns
    -------
    Axes3D: a Poly3DCollection (gid ``'w'``) and the contact line on the plane
    (gid ``'contact_line'``).  x, y in l_g, w in h: the vertical scale is set
    by the box aspect, not by the units.
    """
    if ax is None:
        ax = _new_axes((5.6, 4.6), projection="3d")
    elif getattr(ax, "name", "") != "3d":
        raise ValueError("surface_view needs a 3-D Axes: add_subplot(projection='3d')")
    x, y, r, theta, R = _disk_grid(disc, q, n_r, n_theta)
    W = sample(disc, q, r, theta)
    surf = ax.plot_surface(x, y, W, cmap=cmap, rstride=1, cstride=1, linewidth=0,
                           antialiased=False)
    surf.set_gid("w")
    _draw_contact_line(ax, theta[0], R, "k")                 # on the plane w = 0
    ax.set_box_aspect((1, 1, 0.45))
    ax.set_xlabel(r"$x / \ell_g$")
    ax.set_ylabel(r"$y / \ell_g$")
    ax.set_zlabel(r"$w / h$")
    ax.set_title(_title(disc, q, "lifted sheet"), fontsize="medium")
    return ax


def _hoop_field(disc: Discretisation, q) -> np.ndarray:
    """The unknowns' vector with the Airy functions replaced by sigma_thetatheta
    at the nodes of both patches: what :func:`postbuckling.observables.sample`
    (field 'phi') interpolates spectrally anywhere on the disk."""
    f = disc.unpack(q)
    inner, outer = disc.patches(f.R)
    return disc.pack(Fields(f.W, stresses(inner, f.phi_in)["tt"],
                            flat_stresses(disc, q)["tt"], f.R))


def hoop_stress_map(disc: Discretisation, q, ax=None, n_r: int = 60, n_theta=None, *,
                    r_max=None, cmap="RdBu_r", colorbar=True):
    """sigma_thetatheta over the disk, lifted and flat patches (Fig. 10 c).

    Parameters
    ----------
    disc, q                 the state (as for :func:`top_view`)
    ax : Axes               None: a new figure
    n_r : int               radial grid points inside R(theta) (n_r // 2 beyond it)
    n_theta : int           angular grid points (default 48 m + 1)
    r_max : float           the map's outer radius in l_g (default the sheet's
                            edge A); it starts at the indenter edge x0

    Returns
    -------
    Axes: a QuadMesh (gid ``'sigma_tt'``) whose diverging colour map is
    centred on 0 (TwoSlopeNorm: compression blue, tension red), the contact
    line (gid ``'contact_line'``) and a colour bar in B / (h l_g^2).
    """
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.ticker import MaxNLocator

    ax = _new_axes((5.0, 4.3)) if ax is None else ax
    pr = disc.problem
    x, y, r, theta, R = _disk_grid(disc, q, n_r, n_theta, pr.x0,
                                   pr.A if r_max is None else r_max)
    sig = sample(disc, _hoop_field(disc, q), r, theta, field="phi")
    tiny = 1e-12 * max(float(np.abs(sig).max()), 1e-300)
    norm = TwoSlopeNorm(0.0, min(float(sig.min()), -tiny), max(float(sig.max()), tiny))
    mesh = ax.pcolormesh(x, y, sig, cmap=cmap, norm=norm, shading="gouraud", gid="sigma_tt")
    _draw_contact_line(ax, theta[0], R, "k")
    ticks = np.concatenate([MaxNLocator(3).tick_values(norm.vmin, 0.0),
                            MaxNLocator(5).tick_values(0.0, norm.vmax)])
    ticks = np.unique(ticks[(ticks >= norm.vmin) & (ticks <= norm.vmax)])  # both sides of 0
    return _finish_map(ax, mesh, r"$\sigma_{\theta\theta}\ [B/(h\ell_g^2)]$", colorbar,
                       _title(disc, q, "hoop stress"), ticks)


def bloch_curves(bloch, ax=None, *, m: int | None = None, label: str = ""):
    """The lowest eigenvalue of each Bloch block against d/h
    (a :class:`~postbuckling.secondary.BranchStability`: ``follow
    --stability``, ``postbuckling.secondary.along``); zero marked, the
    secondary bifurcations as vertical lines, wrinkled steps filled."""
    ax = _new_axes((5.2, 3.6)) if ax is None else ax
    d = np.array([s.d_over_h for s in bloch.steps])
    wrinkled = np.array([s.wrinkled for s in bloch.steps])
    lows = np.array([[b.lowest for b in s.blocks] for s in bloch.steps])
    prefix = f"{label} " if label else ""
    for j in range(lows.shape[1]):
        line, = ax.plot(d, lows[:, j], "-", lw=1.2, label=f"{prefix}j = {j}")
        ax.plot(d[wrinkled], lows[wrinkled, j], "o", ms=3, color=line.get_color())
        ax.plot(d[~wrinkled], lows[~wrinkled, j], "o", ms=3, mfc="none",
                color=line.get_color())
    for e in bloch.secondary:
        ax.axvline(e.d_over_h, color="0.5", lw=0.8, ls=":")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("d / h")
    ax.set_ylabel("lowest eigenvalue of block j")
    ax.set_title((f"m = {m}: " if m else "") + "Bloch blocks (filled: wrinkled states)",
                 fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    return ax


def bloch_mode(disc: Discretisation, q, mode, ax=None, n_theta=None, *, cmap="RdBu_r",
               colorbar=True):
    """The critical mode of a Bloch block on the whole disk: the Eulerian
    change of w, Re(exp(i j theta) v), normalised to max 1, on the lifted
    region of the state (a :class:`~postbuckling.spectra.Mode`,
    ``postbuckling.spectra.critical_mode``); the contact line drawn."""
    from basestates import chebyshev
    ax = _new_axes((5.0, 4.3)) if ax is None else ax
    n_theta = PER_WAVELENGTH * disc.m + 1 if n_theta is None else int(n_theta)
    theta = np.linspace(0.0, 2 * np.pi, n_theta)
    R = contact_line(disc, q, theta)
    x0 = disc.problem.x0
    s = chebyshev.nodes(mode.f.shape[0])
    r = x0 + (R[None, :] - x0) * (1 + s[:, None]) / 2
    w = mode.on(theta)
    mesh = ax.pcolormesh(r * np.cos(theta), r * np.sin(theta), w, cmap=cmap, vmin=-1, vmax=1,
                         shading="gouraud", gid="mode")
    _draw_contact_line(ax, theta, R, "k")
    title = (rf"Bloch block $j = {mode.j}$: $\lambda = {mode.value.real:.3g}$, "
             rf"harmonic {mode.harmonic}")
    return _finish_map(ax, mesh, r"$w'$ (max 1)", colorbar, title)
