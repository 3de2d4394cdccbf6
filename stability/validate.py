"""``python -m stability validate``: the README's validation table, recomputed.

Every row is computed here from the toolkit; nothing is typed by hand.  The
paper's numbers are quoted with their equation.  ``--write README.md``
replaces the block between the markers; tests/test_readme.py checks that the
README holds what this command prints, as numbers (``harness.tables.compare``:
the words and integers the same, every other number within its printed
precision, errors within the rounding floor ``FLOOR``).
"""
from __future__ import annotations

import math
import re

import numpy as np

import basestates as bs
from basestates import MATERIALS, Problem, Sheet
from basestates import paper as reference
from harness.tables import Block, error_cell, markdown_table

from .settings import DEFAULTS
from .threshold import find_threshold

START, END = "<!-- validation:start -->", "<!-- validation:end -->"
#: the rounding floor of the relative errors of the convergence table: the
#: base state against N = 160 jitters by ~1e-9 between BLAS builds and thread
#: counts (sigma_rr(R) at N = 64: 9e-09 on one machine, 1e-08 on another), so
#: an error below 1e-8 is printed as the bound and compared as noise
FLOOR = 1e-8
#: the eigenvalue's: its rounding floor is ~1e-8 absolute, so its relative
#: error is printed down to 1e-7
EIGEN_FLOOR = 1e-7
#: the README block this module renders
BLOCK = Block(START, END, FLOOR)


def _pct(value, ref):
    return f"{100 * (value / ref - 1):+.1f} %"


def _richardson(lo, hi, d_lo, d_hi):
    """Limit of a quantity with a d^(-1/2) correction, from d_lo and d_hi."""
    a, b = d_lo ** -0.5, d_hi ** -0.5
    return (hi * a - lo * b) / (a - b)


def base_state_rows():
    rows = []
    d = 1e-4
    s = bs.solve(Problem(nu=0.5, x0=0.000625), d, N=128)
    rows.append(("R / (l_g (d/h)^(1/4)), d/h = 1e-4, r_ind = 6.25e-4 l_g", f"{reference.C_B:.3f} (Eq. 16)",
                 f"{s.X / d ** 0.25:.4f}", _pct(s.X / d ** 0.25, reference.C_B)))
    rows.append(("F / (rho g h l_g^2 (d/h)^(1/2)), same", f"{reference.K_B:.3f} (Eq. 17)",
                 f"{s.F / d ** 0.5:.4f}", _pct(s.F / d ** 0.5, reference.K_B)))
    for outer in ("clamped", "sliding"):
        lo, hi = bs.branch(Problem(nu=1 / 3, x0=0.05, outer=outer), [40.0, 160.0], N=160)
        c = _richardson(lo.X / 40 ** 0.75, hi.X / 160 ** 0.75, 40, 160)
        k = _richardson(lo.F / 40 ** 1.5, hi.F / 160 ** 1.5, 40, 160)
        rows.append((f"c_s = R / (l_g (d/h)^(3/4)), d >> h, nu = 1/3, {outer} edge",
                     f"{reference.C_S:.3f} (Eq. 23)", f"{c:.3f}", _pct(c, reference.C_S)))
        rows.append((f"k_s = F / (rho g h l_g^2 (d/h)^(3/2)), {outer} edge", f"{reference.K_S:.3f} (Eq. 24)",
                     f"{k:.3f}", _pct(k, reference.K_S)))
    p = Problem(nu=1 / 3, x0=1e-3, gravity=0.0, outer="clamped")
    s = bs.solve_fixed_radius(p, 300.0, 1.0, N=160)
    v = s.F / (p.kappa * 300.0 ** 3) * (1 - p.x0 ** (2 / 3)) ** 3
    rows.append(("Schwerin: F a^2 / (E h d^3), no gravity, d/h = 300, r_ind = 1e-3 a",
                 f"{reference.SCHWERIN:.4f} = pi/3 (S6)", f"{v:.4f}", _pct(v, reference.SCHWERIN)))
    return rows


def elite_rows():
    """Fig. 8: the Elite Double 8 sheet over mu = 0 .. 2.  The paper's Table II
    (an image) is not in the text; h = 0.5 mm, a = 150 mm are its Fig. 10 sheet."""
    from .scans import scan
    sheet = Sheet.from_material("elite_double_8", h=0.5e-3, a=0.15, r_ind=1e-3, mu=0.0)
    out = []
    for model in ("coupled", "paper"):
        t = scan(None, {"mu": np.linspace(0.0, 2.0, 9)}, sheet=sheet, model=model,
                 modes=range(4, 16), check=False, progress=False)
        m, d = t.column("m"), t.column("d_w_over_h")
        mono = bool(np.all(np.diff(m) >= 0) and np.all(np.diff(d) > 0))
        out.append(f"m = {int(m[0])} -> {int(m[-1])}, d_w = {d[0] * sheet.h * 1e3:.2f} -> "
                   f"{d[-1] * sheet.h * 1e3:.2f} mm; monotone: {'yes' if mono else 'no'}; "
                   f"{_slip_note(t)}")
    return [(f"Elite Double 8, h = 0.5 mm, a = 150 mm (Fig. 10 sheet), mu = 0 -> 2 "
             f"(tau = 0 -> {2.0 * sheet.a * sheet.h / sheet.l_g ** 2:.2f})",
             "m and d_w/h increase monotonically with mu (Fig. 8)", *out)]


def _slip_note(table) -> str:
    """How the contact region slips at the thresholds of a scan (the default
    partial-slip branch): complete slip at every point, or where it is not."""
    complete = [None if v is None else bool(v) for v in table.column("complete_slip")]
    ratio = table.column("d_star_over_h") / table.column("d_w_over_h")
    if all(v is True for v in complete):
        return f"complete slip at every threshold (d*/d_w <= {np.nanmax(ratio):.2f})"
    n = sum(1 for v in complete if v is False)
    return f"partial slip at {n} of {len(complete)} thresholds (d*/d_w up to " \
           f"{np.nanmax(ratio):.2f})"


def _pair(problem, modes=range(3, 15)):
    out = {}
    for model in ("coupled", "paper"):
        out[model] = find_threshold(problem, modes=modes, model=model, check=False)
    return out


def _fmt(r, sheet=None):
    if sheet is not None:
        return f"m = {r.m}, d_w = {r.d_w_over_h * sheet.h * 1e3:.2f} mm"
    return f"m = {r.m}, d_w/h = {r.d_w_over_h:.2f}"


def threshold_rows():
    rows = []
    for name in ("htv4000", "mold_star_15", "elite_double_8", "ecoflex_00_20"):
        nu = MATERIALS[name]["nu"]
        r = _pair(Problem(nu=nu, x0=0.3))
        rows.append((f"frictionless, a/l_g = inf, x0 = 0.3, nu = {nu} ({name})",
                     f"m = {reference.M0}, d_w/h = {reference.D_W0_OVER_H} (Eqs. 30-31)", _fmt(r["coupled"]), _fmt(r["paper"])))
    for x0 in (0.1, 0.5):
        r = _pair(Problem(nu=0.47, x0=x0))
        rows.append((f"frictionless, a/l_g = inf, nu = 0.47, x0 = {x0}", "(universal)",
                     _fmt(r["coupled"]), _fmt(r["paper"])))
    for A in (20.0, 50.0, 100.0):
        r = _pair(Problem(nu=0.47, x0=0.3, A=A))
        rows.append((f"frictionless, nu = 0.47, x0 = 0.3, a/l_g = {A:g}",
                     f"m ~ {reference.M0} for a/l_g > 20 (Fig. 7a)", _fmt(r["coupled"]), _fmt(r["paper"])))
    for mu, paper in ((0.0, "d_w = 4.4 mm (Fig. 6a)"), (0.32, "m = 8, d_w = 4.9 mm (Figs. 2, 6b)")):
        sheet = Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=mu)
        r = _pair(sheet.problem())
        rows.append((f"Mold Star 15, h = 0.27 mm, a = 104 mm, r_ind = 1 mm, mu = {mu} "
                     f"(tau = {sheet.tau:.3f})", paper, _fmt(r["coupled"], sheet),
                     _fmt(r["paper"], sheet)))
    return rows


def friction_rows(taus=tuple(0.25 * k for k in range(9))):
    """The fitted c of m = m0 (1 + c tau) and d_w/h = (d_w0/h)(1 + c tau)^2 over
    tau < 2 (Eqs. 34-35), and k of d_w/h = k m^2 (Eq. 33), both models."""
    from .fit import fit
    from .scans import scan
    fits, notes = {}, {}
    for A in (33.5, math.inf):
        for model in ("coupled", "paper"):
            t = scan(Problem(nu=0.47, x0=0.32, A=A), {"tau": np.array(taus)}, model=model,
                     modes=range(4, 15), check=False, progress=False)
            fits[A, model] = fit(t)
            notes[A, model] = _slip_note(t)

    def c(f, observable):
        v, lo, hi = f.get(observable, "paper").param("c")
        return f"c = {v:.3f} [{lo:.3f}, {hi:.3f}]"

    def k(f):
        v, lo, hi = f.scaling[0].param("k")
        return f"k = {v:.3f} [{lo:.3f}, {hi:.3f}]"

    rows = []
    for A in (33.5, math.inf):
        where = f"a/l_g = {A:g}, nu = 0.47, x0 = 0.32, tau = 0..2 (9 points)"
        for obs, law, paper in (("m", "c from integer m, m0 fixed (the paper's fit)", f"c = {reference.C} (Fig. 9b)"),
                                ("m_continuous", "c from the continuous m", f"c = {reference.C}"),
                                ("d_w_over_h", "c from d_w/h, d_w0 fixed (Eq. 35)", f"c = {reference.C} (Fig. 9c)")):
            rows.append((f"{law}; {where}", paper, c(fits[A, "coupled"], obs), c(fits[A, "paper"], obs)))
        rows.append((f"d_w/h = k m^2 (Eq. 33); {where}", f"k = {reference.K} (Fig. 9a)",
                     k(fits[A, "coupled"]), k(fits[A, "paper"])))
        rows.append((f"slip at the thresholds (default: partial); {where}",
                     "d* < d_w assumed (Sec. V)", notes[A, "coupled"], notes[A, "paper"]))
    return rows


def _s38_prefactor(problem, delta):
    """(mu rho g / (E h^2))^(1/3) r* / (d/h)^(2/3) = (f / kappa)^(1/3) x* / delta^(2/3)
    with f = tau / A = mu h / l_g (since rho g l_g^4 = B)."""
    s = bs.solve(problem, delta)
    return (problem.friction / problem.kappa) ** (1 / 3) * s.slip_front / delta ** (2 / 3)


def slip_rows():
    """Partial slip against the paper's fits S38 (r*) and S39 (d*), the ratio
    d*/d_w, and the radial tension at R against mu (Fig. S3)."""
    rows = []
    for name, h, a, mu in (("mold_star_15", 0.27e-3, 0.104, 0.32),
                           ("elite_double_8", 0.5e-3, 0.15, 0.44),
                           ("ecoflex_00_20", 1e-3, 0.15, 0.56)):
        p = Sheet.from_material(name, h=h, a=a, mu=mu).problem()
        d_star = bs.slip_onset(p)
        pre = [_s38_prefactor(p, fr * d_star) for fr in (0.25, 0.5, 0.9)]
        rows.append((f"r* (S38): {name}, h = {h * 1e3:g} mm, a = {a * 1e3:g} mm, mu = {mu} "
                     f"(a/l_g = {p.A:.1f}, tau = {p.tau:.2f}); at d = 0.25, 0.5, 0.9 d*",
                     f"{reference.SLIP_FRONT_PREFACTOR} (S38)",
                     ", ".join(f"{v:.3f}" for v in pre)))
    for A in (20.0, 50.0, 100.0):
        taus = (0.3, 1.0, 2.0, 5.0)
        ds = [bs.slip_onset(Problem(nu=0.47, x0=0.3, A=A, tau=t), N=160) for t in taus]
        pre = [d / (A * t ** 0.5) for d, t in zip(ds, taus)]
        slope = np.polyfit(np.log(taus), np.log(ds), 1)[0]
        rows.append((f"d* (S39): l_g d* / (a h tau^(1/2)), a/l_g = {A:g}, tau = 0.3, 1, 2, 5; "
                     "exponent of tau", f"{reference.SLIP_ONSET_PREFACTOR} (S39), 1/2",
                     ", ".join(f"{v:.3f}" for v in pre) + f"; {slope:.3f}"))
    sheet = Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=0.0)
    d_w0 = find_threshold(sheet.problem(), modes=range(5, 10), check=False).d_w_over_h
    mus = (0.1, 0.2, 0.32, 0.5, 1.0)
    s0 = bs.solve(sheet.problem(), d_w0).sigma_rr_X
    ratios = {slip: [bs.solve(Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104,
                                                  r_ind=1e-3, mu=mu).problem(slip=slip),
                              d_w0).sigma_rr_X / s0 for mu in mus]
              for slip in ("partial", "complete")}
    rows.append((f"sigma_rr(R; mu) / sigma_rr(R; 0), Fig. 2 sheet at d = d_w0 = {d_w0:.2f} h, "
                 f"mu = {', '.join(map(str, mus))}", "grows sublinearly with mu (Fig. S3)",
                 "partial: " + ", ".join(f"{v:.3f}" for v in ratios["partial"])
                 + "; complete: " + ", ".join(f"{v:.3f}" for v in ratios["complete"])))
    return rows


def partial_threshold_rows(problem=Problem(nu=0.47, x0=0.3, A=100.0, tau=1.0),
                           modes=range(5, 12)):
    """Per-mode d_w(m)/h on the two branches where d* > d_w."""
    part = find_threshold(problem, modes=modes, check=False, table=True)
    full = find_threshold(problem.with_(slip="complete"), modes=modes, check=False, table=True)
    d_star = bs.slip_onset(problem)
    rows = [(str(a.m), *("stable" if t.d_w_over_h is None else f"{t.d_w_over_h:.3f}"
                         for t in (a, b))) for a, b in zip(part.modes, full.modes)]
    rows.append(("m*, d_w/h", f"{part.m}, {part.d_w_over_h:.3f} (r* = "
                 f"{part.base_state.slip_front:.1f} l_g)", f"{full.m}, {full.d_w_over_h:.3f}"))
    return rows, d_star


def mode_curve_rows(problem=Problem(nu=0.47, x0=0.3), modes=range(4, 15)):
    out = {}
    for model in ("coupled", "paper"):
        r = find_threshold(problem, modes=modes, model=model, check=False, table=True)
        out[model] = {t.m: t.d_w_over_h for t in r.modes}
    return [(str(m), *(("stable" if out[k][m] is None else f"{out[k][m]:.3f}") for k in ("coupled", "paper")))
            for m in modes]


def convergence_rows(ns=(16, 24, 32, 48, 64, 96)):
    """Relative errors at d/h = 16 (nu = 0.47, x0 = 0.3) against N = 160 (base)
    and N_mode = 64 (eigenvalue of m = 7, coupled)."""
    from .spectrum import smallest
    p = Problem(nu=0.47, x0=0.3)
    ref = bs.solve(p, 16.0, N=160)
    lam_ref = smallest(ref, 7, N=64).value
    rows = []
    for n in ns:
        s = bs.solve(p, 16.0, N=n, start=ref)
        e = [abs(s.X / ref.X - 1), abs(s.F / ref.F - 1), abs(s.sigma_rr_X / ref.sigma_rr_X - 1)]
        try:
            lam = (error_cell(abs(smallest(ref, 7, N=n).value / lam_ref - 1), EIGEN_FLOOR)
                   if n <= 48 else "-")
        except RuntimeError:
            lam = "unresolved"
        rows.append((str(n), *(error_cell(v, FLOOR) for v in e), lam))
    return rows


def convergence_figure(path):
    """Write the spectral-convergence figure of the README (errors against N)."""
    from .plot import convergence
    from .spectrum import smallest
    p = Problem(nu=0.47, x0=0.3)
    ref = bs.solve(p, 16.0, N=160)
    ns = [16, 20, 24, 32, 40, 48, 64, 80, 96, 128]
    base = {"R": [], "F": [], "sigma_rr(R)": []}
    for n in ns:
        s = bs.solve(p, 16.0, N=n, start=ref)
        base["R"].append(abs(s.X / ref.X - 1))
        base["F"].append(abs(s.F / ref.F - 1))
        base["sigma_rr(R)"].append(abs(s.sigma_rr_X / ref.sigma_rr_X - 1))
    series = {f"base state {k}, d/h = 16": (ns, v) for k, v in base.items()}
    from . import eigen
    from .operator import assemble
    for m in (7, 14):                    # the eigenvalue nearest the converged one
        lam_ref = smallest(ref, m, N=64).value
        mn = list(range(10, 34, 2))
        errs = []
        for n in mn:
            P = assemble(ref, m, N=n)
            errs.append(float(np.min(np.abs(eigen.solve(P.lhs, P.rhs).values - lam_ref)) / abs(lam_ref)))
        series[f"lambda_min, m = {m}, coupled"] = (mn, errs)
    fig = convergence(series, title="nu = 0.47, x0 = 0.3, a/l_g = inf")
    fig.savefig(path, dpi=110, format="png")


def _partial_block():
    rows, d_star = partial_threshold_rows()
    return [f"Per-mode d_w(m)/h where d* > d_w: a/l_g = 100, tau = 1, nu = 0.47, x0 = 0.3 "
            f"(d*/h = {d_star:.2f}):", "",
            markdown_table(("m", "partial slip (default)", "complete slip"), rows), ""]


def render() -> str:
    parts = [START,
             "Base states (`basestates`): limits against the paper.",
             "",
             markdown_table(("quantity", "paper", "computed", "difference"), base_state_rows()),
             "",
             "Wrinkling threshold (`stability threshold`), default model `coupled` beside the "
             f"paper's Eq. 29 (`paper`); N = {DEFAULTS.N}, N_base = {DEFAULTS.N_base}, modes 3..14.",
             "",
             markdown_table(("case", "paper (FES)", "coupled (default)", "paper model, Eq. 29"),
                    threshold_rows() + elite_rows()),
             "",
             "Friction (`stability scan` + `stability fit`): fits over tau < 2, 95 % intervals.",
             "",
             markdown_table(("fit", "paper", "coupled (default)", "paper model, Eq. 29"), friction_rows()),
             "",
             "Partial slip (the default loading branch): the slip front r* and the onset of "
             "complete slip d* against the paper's fits, and the radial tension at R.",
             "",
             markdown_table(("quantity", "paper", "computed (coupled)"), slip_rows()),
             "",
             *_partial_block(),
             "Per-mode threshold d_w(m)/h, frictionless, a/l_g = inf, x0 = 0.3, nu = 0.47:",
             "",
             markdown_table(("m", "coupled", "paper model"), mode_curve_rows()),
             "",
             "Spectral convergence at d/h = 16 (nu = 0.47, x0 = 0.3): relative error of the "
             "base state against N = 160 and of lambda_min(m = 7, coupled) against N = 64 "
             f"(errors below the rounding floor, {FLOOR:.0e} for the base state and {EIGEN_FLOOR:.0e} for "
             "the eigenvalue, whose floor is ~1e-8 absolute, are printed as bounds; 'unresolved': no "
             "eigenfunction passes the tail test).",
             "",
             markdown_table(("N", "R", "F", "sigma_rr(R)", "lambda_min"), convergence_rows()),
             END]
    return "\n".join(parts)
