"""Figures of the wrinkling toolkit (matplotlib, no pyplot state).

Every function takes data or results, an optional ``ax`` (a matplotlib Axes,
or a pair of Axes for the two-panel figures) and returns the Figure it drew
on.  Figures are created with :class:`matplotlib.figure.Figure` directly, never
through :mod:`matplotlib.pyplot`, so nothing is left registered in pyplot and
the module works with any backend (Agg included); ``fig.savefig(path)`` writes
PNG or PDF.  In Jupyter, run ``%matplotlib inline`` once so that a returned
Figure is displayed.

Units are those of the toolkit (docs/derivation.md section 1): lengths in the plane in
l_g, deflections in h, stresses in B / (h l_g^2).

The paper's reference values drawn as dashed lines (Yoshida & Wada;
:mod:`basestates.paper`, imported here as ``reference``):

* m0 = 7, d_w0 / h = 16.33 (Eqs. 30-31, Fig. 7),
* m = m0 (1 + c tau), d_w / h = (d_w0 / h)(1 + c tau)^2 with c = 0.14 (Eqs. 34-35,
  Fig. 9 b, c),
* d_w / h = 0.33 m^2 (Eq. 33, Fig. 9 a),
* a / l_g = 16.3, the Type-I/II boundary below which global buckling comes
  first (Eq. 38, Fig. 7 a).
"""
from __future__ import annotations

import math

import numpy as np

from basestates import paper as reference
from .modemap import neutral_curve

__all__ = ["stability_map", "friction_curves", "dw_vs_m2", "m_vs_size", "wrinkle_mode",
           "stress_profile", "convergence"]


# --------------------------------------------------------------------------- helpers

def _mpl():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("stability.plot needs matplotlib: pip install matplotlib") from exc
    return Figure


def _root_figure(ax):
    try:
        return ax.get_figure(root=True)       # matplotlib >= 3.10 (subfigures)
    except TypeError:
        return ax.figure


def _axes(ax, n=1, figsize=None):
    """(figure, list of n axes): the given axes, or a new Figure with n panels."""
    if ax is None:
        Figure = _mpl()
        fig = Figure(figsize=figsize or (4.8 * n, 3.8), layout="constrained")
        axes = [fig.add_subplot(1, n, i + 1) for i in range(n)]
        return fig, axes
    axes = list(ax) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
    if len(axes) != n:
        raise ValueError(f"this figure has {n} panel(s): pass ax as {n} Axes, got {len(axes)}")
    return _root_figure(axes[0]), axes


def _integer_locator():
    from matplotlib.ticker import MaxNLocator
    return MaxNLocator(integer=True)


def _as_float(values):
    """Array of floats with None -> NaN."""
    return np.array([np.nan if v is None else float(v) for v in np.atleast_1d(values)],
                    dtype=float)


# --------------------------------------------------------------------------- stability map

def stability_map(deltas, modes, lam, ax=None, *, cmap="RdBu", colorbar=True,
                  title=None):
    """lambda_min(d/h, m) as a diverging colour map centred at 0.

    Parameters
    ----------
    deltas : (n,) increasing lifts d / h;  modes : (k,) azimuthal wavenumbers
    lam : (n, k) array, lambda_min(deltas[i], modes[j]) as returned by
        :func:`stability.modemap.mode_curve`
    ax : Axes, optional

    Blue (lambda > 0) is stable, red (lambda < 0) unstable.  The neutral curve
    lambda = 0 is drawn as a contour (gid ``'neutral'``) and, mode by mode, as
    the interpolated thresholds d_w(m) (markers, gid ``'neutral_points'``);
    the first unstable mode m* = argmin_m d_w(m) is starred (gid ``'m_star'``).
    """
    from matplotlib import colors

    deltas = np.asarray(deltas, dtype=float)
    modes = np.asarray(list(modes), dtype=float)
    lam = np.asarray(lam, dtype=float)
    if lam.shape != (deltas.size, modes.size):
        raise ValueError(f"lam has shape {lam.shape}, expected (len(deltas), len(modes)) = "
                         f"({deltas.size}, {modes.size})")
    fig, (ax,) = _axes(ax, 1, figsize=(5.2, 4.0))
    finite = lam[np.isfinite(lam)]
    lo = float(finite.min()) if finite.size else -1.0
    hi = float(finite.max()) if finite.size else 1.0
    span = max(abs(lo), abs(hi), 1e-300)
    lo = min(lo, -1e-3 * span)
    hi = max(hi, 1e-3 * span)
    norm = colors.TwoSlopeNorm(vmin=lo, vcenter=0.0, vmax=hi)
    mesh = ax.pcolormesh(modes, deltas, lam, cmap=cmap, norm=norm, shading="nearest")
    mesh.set_gid("lambda_min")
    if colorbar:
        cb = fig.colorbar(mesh, ax=ax)
        cb.set_label(r"$\lambda_{\min}(d/h,\, m)$")
    if modes.size > 1 and deltas.size > 1 and lo < 0 < hi and np.nanmin(lam) < 0 < np.nanmax(lam):
        cs = ax.contour(modes, deltas, lam, levels=[0.0], colors="k", linewidths=1.2)
        cs.set_gid("neutral")
    dw = neutral_curve(deltas, lam)
    ok = np.isfinite(dw)
    if ok.any():
        (pts,) = ax.plot(modes[ok], dw[ok], "o", color="k", ms=4, mfc="white",
                         label=r"$d_w(m)/h$ ($\lambda = 0$)")
        pts.set_gid("neutral_points")
        j = int(np.nanargmin(dw))
        (star,) = ax.plot([modes[j]], [dw[j]], "*", color="gold", mec="k", ms=14,
                          label=rf"$m^* = {modes[j]:.0f}$, $d_w/h \approx {dw[j]:.3g}$")
        star.set_gid("m_star")
        ax.legend(loc="upper right", fontsize="small", framealpha=0.85)
    ax.set_xlabel(r"azimuthal wavenumber $m$")
    ax.set_ylabel(r"lift $d/h$")
    ax.set_xticks(modes)
    ax.set_title(title or "stability map (stable $\\lambda>0$, unstable $\\lambda<0$)",
                 fontsize="medium")
    return fig


# --------------------------------------------------------------------------- friction (Fig. 9)

def _fit_value(fit, *names, default=None):
    for n in names:
        v = getattr(fit, n, None)
        if v is not None:
            return float(v)
    return default


def friction_curves(tau, m, d_w_over_h, fit=None, ax=None, *, m_continuous=None,
                    paper=True, label="this toolkit"):
    """m(tau) and d_w/h(tau) in two panels (the paper's Fig. 9 b, c).

    Parameters
    ----------
    tau : (n,) relative frictional stress mu a h / l_g^2
    m : (n,) first unstable mode m*;  d_w_over_h : (n,) thresholds (None/NaN allowed)
    fit : optional FitResult (``stability.fit.fit``) with c, c_low, c_high, m0,
        d_w0_over_h: drawn as solid lines m0 (1 + c tau), (d_w0/h)(1 + c tau)^2,
        the band c_low .. c_high shaded.
    ax : optional pair of Axes
    m_continuous : optional (n,) minimiser of d_w(m) over real m, drawn as a line
    paper : draw the paper's dashed lines (c = 0.14, m0 = 7, d_w0/h = 16.33)
    """
    tau = _as_float(tau)
    m = _as_float(m)
    dw = _as_float(d_w_over_h)
    if not (tau.size == m.size == dw.size):
        raise ValueError("tau, m and d_w_over_h must have the same length")
    fig, (a1, a2) = _axes(ax, 2)
    order = np.argsort(tau)
    tmax = float(np.nanmax(tau)) if np.isfinite(tau).any() else 1.0
    tt = np.linspace(0.0, max(tmax, 1e-12) * 1.05, 200)
    a1.plot(tau[order], m[order], "o", color="C0", label=f"$m^*$ ({label})", gid="data_m")
    if m_continuous is not None:
        mc = _as_float(m_continuous)
        a1.plot(tau[order], mc[order], "-", color="C0", alpha=0.5, lw=1,
                label="continuous $m$", gid="data_m_continuous")
    a2.plot(tau[order], dw[order], "s", color="C3", label=f"$d_w/h$ ({label})", gid="data_dw")
    if paper:
        R = reference
        a1.plot(tt, R.M0 * (1 + R.C * tt), "k--", lw=1,
                label=rf"paper: ${R.M0:.0f}(1 + {R.C}\,\tau)$", gid="paper_m")
        a2.plot(tt, R.D_W0_OVER_H * (1 + R.C * tt) ** 2, "k--", lw=1,
                label=rf"paper: ${R.D_W0_OVER_H}(1 + {R.C}\,\tau)^2$", gid="paper_dw")
    if fit is not None:
        c = _fit_value(fit, "c")
        m0 = _fit_value(fit, "m0", default=reference.M0)
        d0 = _fit_value(fit, "d_w0_over_h", "d_w0", default=reference.D_W0_OVER_H)
        lo = _fit_value(fit, "c_low")
        hi = _fit_value(fit, "c_high")
        if c is not None and math.isfinite(c):
            a1.plot(tt, m0 * (1 + c * tt), "-", color="C2",
                    label=rf"fit: $c = {c:.3f}$, $m_0 = {m0:.3g}$", gid="fit_m")
            a2.plot(tt, d0 * (1 + c * tt) ** 2, "-", color="C2",
                    label=rf"fit: $c = {c:.3f}$, $d_{{w0}}/h = {d0:.4g}$", gid="fit_dw")
            if lo is not None and hi is not None and math.isfinite(lo) and math.isfinite(hi):
                a1.fill_between(tt, m0 * (1 + lo * tt), m0 * (1 + hi * tt), color="C2",
                                alpha=0.15, lw=0, gid="fit_band_m")
                a2.fill_between(tt, d0 * (1 + lo * tt) ** 2, d0 * (1 + hi * tt) ** 2,
                                color="C2", alpha=0.15, lw=0, gid="fit_band_dw")
    a1.set_xlabel(r"$\tau = \mu a h / \ell_g^2$")
    a1.set_ylabel(r"number of wrinkles $m$")
    a1.yaxis.set_major_locator(_integer_locator())
    a2.set_xlabel(r"$\tau = \mu a h / \ell_g^2$")
    a2.set_ylabel(r"$d_w / h$")
    a1.set_title("(b) wrinkle number", fontsize="medium")
    a2.set_title("(c) onset lift", fontsize="medium")
    for a in (a1, a2):
        a.legend(fontsize="small")
    return fig


def dw_vs_m2(m, d_w_over_h, ax=None, *, tau=None, paper=True, fit_line=True,
             label="this toolkit"):
    """d_w/h against m with the paper's d_w/h = 0.33 m^2 (Fig. 9 a).

    ``m`` may be integer m* or the continuous minimiser.  With ``tau`` the
    points are coloured by tau (a colour bar is added).  With ``fit_line`` the
    least-squares k of d_w/h = k m^2 through our points is drawn (dotted).
    """
    m = _as_float(m)
    dw = _as_float(d_w_over_h)
    if m.size != dw.size:
        raise ValueError("m and d_w_over_h must have the same length")
    fig, (ax,) = _axes(ax, 1, figsize=(4.8, 3.8))
    ok = np.isfinite(m) & np.isfinite(dw)
    if tau is not None:
        t = _as_float(tau)
        sc = ax.scatter(m[ok], dw[ok], c=t[ok], cmap="viridis", edgecolors="k", zorder=3,
                        label=label)
        fig.colorbar(sc, ax=ax).set_label(r"$\tau$")
    else:
        sc = ax.scatter(m[ok], dw[ok], color="C0", edgecolors="k", zorder=3, label=label)
    sc.set_gid("data")
    lo = min(np.nanmin(m[ok]) if ok.any() else 5.0, reference.M0) * 0.9
    hi = max(np.nanmax(m[ok]) if ok.any() else 9.0, reference.M0) * 1.1
    mm = np.linspace(lo, hi, 100)
    if paper:
        ax.plot(mm, reference.K * mm ** 2, "k--", lw=1,
                label=rf"paper: ${reference.K}\,m^2$", gid="paper")
    if fit_line and ok.sum() >= 1:
        k = float(np.sum(dw[ok] * m[ok] ** 2) / np.sum(m[ok] ** 4))
        ax.plot(mm, k * mm ** 2, ":", color="C0", lw=1.5,
                label=rf"ours: ${k:.3f}\,m^2$", gid="fit")
    ax.set_xlabel(r"number of wrinkles $m$")
    ax.set_ylabel(r"$d_w / h$")
    ax.xaxis.set_major_locator(_integer_locator())
    ax.set_title(r"(a) $d_w/h$ against $m$", fontsize="medium")
    ax.legend(fontsize="small")
    return fig


# --------------------------------------------------------------------------- finite sheet (Fig. 7)

def m_vs_size(a_over_lg, m, ax=None, *, d_w_over_h=None, m_continuous=None, paper=True,
              label="this toolkit"):
    """Wrinkle number m against the sheet size a / l_g (Fig. 7 a).

    Dashed: the paper's m0 = 7 for a >> l_g; dotted: a / l_g = 16.3 (Eq. 38),
    below which the paper finds global buckling before wrinkling.  With
    ``d_w_over_h`` a second panel shows d_w/h against a/l_g with 16.33 dashed.
    """
    a = _as_float(a_over_lg)
    m = _as_float(m)
    if a.size != m.size:
        raise ValueError("a_over_lg and m must have the same length")
    two = d_w_over_h is not None
    fig, axes = _axes(ax, 2 if two else 1)
    a1 = axes[0]
    order = np.argsort(a)
    a1.plot(a[order], m[order], "o", color="C0", label=f"$m^*$ ({label})", gid="data_m")
    if m_continuous is not None:
        mc = _as_float(m_continuous)
        a1.plot(a[order], mc[order], "-", color="C0", alpha=0.5, lw=1,
                label="continuous $m$", gid="data_m_continuous")
    if paper:
        a1.axhline(reference.M0, color="k", ls="--", lw=1,
                   label=rf"paper: $m_0 = {reference.M0}$",
                   gid="paper_m0")
        a1.axvline(reference.A_TYPE_BOUNDARY, color="gray", ls=":", lw=1,
                   label=rf"$a/\ell_g = {reference.A_TYPE_BOUNDARY}$ (Eq. 38)",
                   gid="paper_boundary")
    a1.set_xscale("log")
    a1.set_xlabel(r"$a / \ell_g$")
    a1.set_ylabel(r"number of wrinkles $m$")
    a1.yaxis.set_major_locator(_integer_locator())
    a1.set_title("(a) finite sheet, frictionless", fontsize="medium")
    a1.legend(fontsize="small")
    if two:
        a2 = axes[1]
        dw = _as_float(d_w_over_h)
        a2.plot(a[order], dw[order], "s", color="C3", label=f"$d_w/h$ ({label})",
                gid="data_dw")
        if paper:
            a2.axhline(reference.D_W0_OVER_H, color="k", ls="--", lw=1,
                       label=rf"paper: $d_{{w0}}/h = {reference.D_W0_OVER_H}$", gid="paper_dw0")
            a2.axvline(reference.A_TYPE_BOUNDARY, color="gray", ls=":", lw=1)
        a2.set_xscale("log")
        a2.set_xlabel(r"$a / \ell_g$")
        a2.set_ylabel(r"$d_w / h$")
        a2.set_title("onset lift", fontsize="medium")
        a2.legend(fontsize="small")
    return fig


# --------------------------------------------------------------------------- mode shape (Fig. 1 e)

def wrinkle_mode(result, ax=None, *, eps=None, n_r=120, n_theta=361, margin=1.15,
                 clip=True, cmap="viridis", colorbar=True):
    """Colour map of w(x, y) = w0(r) + eps f(r) cos(m theta) (like Fig. 1 e).

    Parameters
    ----------
    result : ThresholdResult (``.eigenpair`` with x, f, m and ``.base_state``)
    eps : amplitude of the mode in units of h (f is normalised to max|f| = 1);
        default 0.15 d/h, enough to see the m lobes.
    margin : the plot extends to margin x R (the flat contact region, w = 0)
    clip : the sheet cannot go below the plane: w = max(w, 0)

    Lengths in l_g, w in h.  The detachment circle r = R is drawn dashed
    (gid ``'detachment'``), the indenter edge dotted.
    """
    from basestates import chebyshev as cheb

    pair = result.eigenpair
    base = result.base_state
    m = int(pair.m)
    x0, X = base.problem.x0, base.X
    delta = base.delta
    eps = 0.15 * delta if eps is None else float(eps)
    f_nodes = np.asarray(pair.f, dtype=float)
    xn = np.asarray(pair.x, dtype=float)
    r = np.concatenate([np.linspace(0.0, x0, max(4, n_r // 10), endpoint=False),
                        x0 + (X - x0) * (1 - np.cos(np.linspace(0, np.pi, n_r))) / 2,
                        np.linspace(X, margin * X, max(4, n_r // 6))[1:]])
    w0 = np.zeros_like(r)
    f = np.zeros_like(r)
    inner = r < x0
    lifted = (r >= x0) & (r <= X)
    w0[inner] = delta
    w0[lifted] = base.lifted(np.clip(r[lifted], x0, X))["W"]
    s = 2.0 * (np.clip(r[lifted], xn[0], xn[-1]) - xn[0]) / (xn[-1] - xn[0]) - 1.0
    f[lifted] = cheb.interp(xn.size, s) @ f_nodes
    th = np.linspace(0.0, 2 * np.pi, n_theta)
    Rg, Tg = np.meshgrid(r, th, indexing="ij")
    Wg = w0[:, None] + eps * f[:, None] * np.cos(m * Tg)
    if clip:
        Wg = np.maximum(Wg, 0.0)
    fig, (ax,) = _axes(ax, 1, figsize=(4.8, 4.2))
    mesh = ax.pcolormesh(Rg * np.cos(Tg), Rg * np.sin(Tg), Wg, cmap=cmap, shading="gouraud")
    mesh.set_gid("w")
    if colorbar:
        fig.colorbar(mesh, ax=ax, shrink=0.85).set_label(r"$w / h$")
    ax.plot(X * np.cos(th), X * np.sin(th), "w--", lw=0.8, gid="detachment")
    ax.plot(x0 * np.cos(th), x0 * np.sin(th), "w:", lw=0.8, gid="indenter")
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x / \ell_g$")
    ax.set_ylabel(r"$y / \ell_g$")
    ax.set_title(rf"mode $m = {m}$ at $d/h = {delta:.4g}$ ($R/\ell_g = {X:.3g}$, "
                 rf"$\varepsilon = {eps:.3g}\,h$)", fontsize="medium")
    return fig


# --------------------------------------------------------------------------- stresses (Figs. 4, 6)

def stress_profile(state, ax=None, *, label=None, linestyle="-", n=301, x_max=None,
                   shade=True, legend=True):
    """sigma_rr and sigma_tt against r / R, the contact region r > R shaded.

    Parameters
    ----------
    state : basestates.BaseState
    label : prefix of the legend entries (e.g. 'mu = 0.32, sliding')
    linestyle : line style of both components (call twice on one ``ax`` to
        compare states: e.g. sliding solid, clamped dashed)
    x_max : end of the contact region drawn, in x = r / l_g (default
        min(A, 4 R); a clamped state has no contact-region solution)

    Stresses in B / (h l_g^2), the paper's h sigma / (B / l_g^2).  The
    sigma_tt = 0 line and the detachment line r = R are drawn thin.
    Lines: gids ``'sigma_rr'`` and ``'sigma_tt'``; shading ``'contact'``.
    """
    prof = state.profile(n_lifted=n, n_contact=n, x_max=x_max)
    X = state.X
    xr = prof.x / X
    fig, (ax,) = _axes(ax, 1, figsize=(5.0, 3.8))
    pre = "" if label is None else f"{label}: "
    (l1,) = ax.plot(xr, prof.sigma_rr, linestyle, color="C0",
                    label=pre + r"$\sigma_{rr}$")
    (l2,) = ax.plot(xr, prof.sigma_tt, linestyle, color="C3",
                    label=pre + r"$\sigma_{\theta\theta}$")
    l1.set_gid("sigma_rr")
    l2.set_gid("sigma_tt")
    already = any(p.get_gid() == "contact" for p in ax.patches)
    if shade and not already:
        span = ax.axvspan(1.0, 1e6, color="0.88", zorder=0, label="contact region")
        span.set_gid("contact")
        ax.axhline(0.0, color="k", lw=0.5)
    right = max(float(np.max(line.get_xdata())) for line in ax.lines
                if line.get_gid() in ("sigma_rr", "sigma_tt"))
    ax.set_xlim(0.0, max(right, 1.3))
    ax.set_xlabel(r"$r / R$")
    ax.set_ylabel(r"$h\sigma / (B/\ell_g^2)$")
    if legend:
        ax.legend(fontsize="small")
    return fig


def convergence(series, ax=None, *, title=None):
    """Spectral convergence: errors against N on a semi-log axis.

    ``series`` maps a label to ``(N, errors)``; exponential convergence is a
    straight line, an algebraic one a curve flattening out.  Errors at or below
    zero (exact to rounding) are left out.
    """
    fig, (ax,) = _axes(ax)
    for label, (ns, errs) in series.items():
        ns, errs = np.asarray(ns, float), np.asarray(errs, float)
        keep = errs > 0
        ax.semilogy(ns[keep], errs[keep], "o-", label=label)
    ax.set_xlabel("Chebyshev points N")
    ax.set_ylabel("relative error")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize="small")
    if title:
        ax.set_title(title, fontsize="medium")
    return fig
