"""``python -m postbuckling validate``: the README's postbuckling table, recomputed.

Checks 5, 6 and 6b are the Bloch-Floquet stability (docs/postbuckling.md sections 7
and 9: 6b with friction),
check 7 friction (section 9), check 8 the 1-D ruck benchmark (section 10).

Every number is computed here: the 2-D solver against ``basestates`` (check 1
of the issue: the axisymmetric state and its convergence in n_in), against
``stability`` (check 2: the bifurcation at d_w(m) for m = 6, 7, 8) and along
the branch (checks 3 and 4: super- or subcritical, the square-root law and
F(d) to 1.5 d_w).  ``--write README.md`` replaces the block between the
markers; tests/test_readme.py checks that the README holds what this prints,
as numbers (``harness.tables.compare``, errors within the rounding floor
``FLOOR``).
"""
from __future__ import annotations

import basestates
from harness.blas import single_threaded
from basestates import Problem, Sheet
from stability import Settings as StabilitySettings, find_threshold
from harness.tables import Block, error_cell, markdown_table

from pathfollow import bracketed_root

from .axisymmetric import axisymmetric_branch, spread
from .bifurcation import locate

from . import ruck
from .continuation import discretisation, follow
from .indicators import energy_balance
from .observables import force
from .settings import DEFAULTS
from .spectra import harmonic_eigenvalue, verdicts

__all__ = ["render", "BLOCK", "FIG2", "START", "END", "FLOOR"]

START, END = "<!-- postbuckling:start -->", "<!-- postbuckling:end -->"
#: the Fig. 2 sheet, frictionless (the issue's test case)
FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)
#: the lifts of check 1 and the resolutions of its convergence study
CHECK1_LIFTS = (8.0, 16.0)
CHECK1_N = (32, 40, 48, 56, 64, 80)
#: the lifts of the branch table, in units of the linear d_w(m*)
BRANCH_LIFTS = (0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5)
#: the rounding floor of check 1's relative errors: they jitter by ~3e-9 from
#: one machine to the next (F at d/h = 8, n_in = 64: 2.9e-08 and 3.2e-08), so
#: an error below 1e-8 is printed as the bound and compared as noise
FLOOR = 1e-8
#: the README block this module renders
BLOCK = Block(START, END, FLOOR)


def _e(value):
    return error_cell(value, FLOOR, digits=2)


#: the reproducibility of the branch table's indicators.  Along the tangent
#: (until 2026-12-21) the energy identity of one state varied by a few 1e-6
#: with the path that reached it (3.2e-6 .. 8.2e-6 at (80, 30, 16), d/h = 20:
#: the tangent's error along the Jacobian's near-null Airy mode,
#: docs/postbuckling.md section 5, "Reproducibility"); between the
#: equilibria at delta -+ h it varies by 7e-8 there.  The table keeps the
#: floor until it has been regenerated on more than one machine: below it
#: an identity is printed as the bound
INDICATOR_FLOOR = 1e-5


def _indicator(value):
    """An indicator to one digit, or the bound below INDICATOR_FLOOR (the
    tails and the identity of states reached along other paths differ in
    their second digit)."""
    return error_cell(value, INDICATOR_FLOOR, digits=1)


def _pct(value, ref):
    p = 100 * (value / ref - 1)
    return f"{0.0 if abs(p) < 5e-3 else p:+.2f} %"


def axisymmetric_rows():
    ref = {d: basestates.solve(FIG2, d, N=160) for d in CHECK1_LIFTS}
    rows = []
    for n in CHECK1_N:
        one = discretisation(FIG2, 2, DEFAULTS.with_(n_in=n), 1)
        cells = [str(n)]
        for s in axisymmetric_branch(one, CHECK1_LIFTS):
            r = ref[s.delta]
            cells += [_e(abs(one.unpack(s.q).R[0] / r.X - 1)), _e(abs(force(one, s.q) / r.F - 1))]
        rows.append(cells)
    head = [f"{r.X:.6f}" for r in ref.values()], [f"{r.F:.4f}" for r in ref.values()]
    return rows, head


def bifurcation_rows(linear):
    d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}
    rows = []
    for m in (6, 7, 8):
        cells = [str(m), f"{d_w[m]:.5f}"]
        for n in (48, DEFAULTS.n_in):
            b = locate(discretisation(FIG2, m, DEFAULTS.with_(n_in=n), 2),
                       (0.95 * d_w[m], 1.05 * d_w[m]))
            cells += [f"{b.delta:.5f}", f"{100 * (b.delta / d_w[m] - 1):+.4f} %"]
        rows.append(cells)
    return rows


def _num(value, fmt):
    return "-" if value is None else format(value, fmt)


def _why(branch) -> str:
    """Why a branch is not converged: where it stopped, or from which lift its
    states miss which indicator's tolerance."""
    if not branch.complete:
        return branch.message
    bad = branch.unresolved()
    names = sorted({name for _, f in bad for name, *_ in f})
    return f"unresolved from d/h = {bad[0][0]:.2f} ({', '.join(names)})" if bad else \
        "a contact check failed"


def branch_rows(linear):
    """The m* branch to 1.5 d_w, and the onset of m*-1, m*+1."""
    rows, table = [], []
    for m in (linear.m - 1, linear.m, linear.m + 1):
        d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}[m]
        lifts = BRANCH_LIFTS if m == linear.m else BRANCH_LIFTS[:3]
        b = follow(FIG2, m, [f * d_w for f in lifts])
        kind = {True: "yes", False: "no (subcritical)", None: "no bifurcation"}[b.supercritical]
        rows.append([str(m), _num(b.d_w_over_h, ".4f"), kind, _num(b.pitchfork, ".2f"),
                     _num(b.amplitude_exponent, ".4f"), _num(b.amplitude_coefficient, ".4f"),
                     "yes" if b.converged else f"no: {_why(b)}",
                     "; ".join(f"{e.kind} of {e.wavenumber} at {e.d_over_h:.4f}"
                               for e in b.events) or "none"])
        if m == linear.m:
            by_lift = {s.d_over_h: s for s in b.steps}
            for f in lifts:
                s = by_lift.get(f * d_w)
                if s is None:
                    table.append([f"{f:.2f}", f"{f * d_w:.3f}"] + ["not reached"] * 10)
                    continue
                table.append([f"{f:.2f}", f"{s.d_over_h:.3f}", f"{s.F_tilde:.2f}",
                              f"{s.F_axisymmetric:.2f}", _pct(s.F_tilde, s.F_axisymmetric),
                              f"{s.amplitude_over_h:.4f}", f"{s.peak_to_peak_over_h:.4f}",
                              f"{s.R_min_over_lg:.3f} - {s.R_max_over_lg:.3f}",
                              _indicator(s.energy_gap),
                              _indicator(max(s.radial_tail, s.angular_tail)),
                              "yes" if s.converged else "no",
                              "yes" if s.stable else "no",
                              f"{s.n_in}, {s.n_out}, {s.n_theta}"])
    return rows, table


#: the harmonics of check 5 (blocks j = 0..2 of the 7-fold period)
BLOCH_HARMONICS = (5, 6, 7, 8, 9)


#: the radial resolutions of check 5 (the default and a finer one)
BLOCH_N_IN = (DEFAULTS.n_in, 96)


def _bloch_zero(disc, h, d_w):
    """The lift where harmonic h's eigenvalue in its Bloch block of disc's
    period crosses zero at axisymmetric states (Brent near the linear d_w)."""
    m, one = disc.m, disc.with_theta(1)
    j = min(h % m, m - h % m)
    start = axisymmetric_branch(one, [0.99 * d_w])[0]

    def lam(delta):
        q = spread(disc, axisymmetric_branch(one, [delta], start)[0].q)
        return harmonic_eigenvalue(disc, q, delta, j, h)

    return j, bracketed_root(lam, 0.995 * d_w, 1.005 * d_w, xtol=1e-7).x


def bloch_rows(linear, m: int = 7):
    """Check 5: the zero of each harmonic's eigenvalue in its Bloch block of
    the m-fold period, at axisymmetric states, against the toolkit's d_w."""
    d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}
    discs = [discretisation(FIG2, m, DEFAULTS.with_(n_in=n), 2) for n in BLOCH_N_IN]
    rows = []
    for h in BLOCH_HARMONICS:
        cells = []
        for disc in discs:      # the period's harmonics k m + j, |k| <= 2
            j, root = _bloch_zero(disc, h, d_w[h])
            p = 100 * (root / d_w[h] - 1)
            cells += [f"{root:.5f}", f"{0.0 if abs(p) < 5e-5 else p:+.4f} %"]   # no -0.0000
        rows.append([str(j), str(h), f"{d_w[h]:.5f}"] + cells)
    return rows


#: check 6: each branch's lift, in units of its linear d_w
BORN_AT = 1.01
#: check 6b (with friction): closer to onset, since the 7-fold branch with
#: friction restabilises in block 1 between 18.75 h and 19.1 h = 1.005 and
#: 1.024 d_w(7) (docs/postbuckling.md section 9)
FRICTION_BORN_AT = 1.002
#: the columns of checks 6 and 6b
BORN_HEADER = ("m", "d/h", "wrinkled", "lowest eigenvalue per block j (harmonic)", "stable",
               "converged")


def born_rows(linear, problem=FIG2, born_at=BORN_AT):
    """Checks 6 and 6b: the Bloch verdicts of the branches m* - 1, m*, m* + 1 of
    ``problem`` at ``born_at`` times their linear d_w(m) (default grid; each
    state's indicators stated)."""
    d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}
    rows = []
    for m in (linear.m - 1, linear.m, linear.m + 1):
        b = follow(problem, m, [born_at * d_w[m]])
        s = b.steps[-1]
        v = verdicts(b.grid(s), s.q, s.d_over_h)
        rows.append([str(m), f"{s.d_over_h:.4f}", "yes" if s.wrinkled else "no",
                     " ".join(f"{x.lowest:+.4f} ({x.harmonic})" for x in v),
                     "yes" if all(x.stable for x in v) else
                     "no: j = " + ", ".join(str(x.j) for x in v if not x.stable),
                     "yes" if s.converged and s.feasible else "no"])
    return rows


#: check 7: the Fig. 2 sheet with its friction (mu = 0.32) and a sheet at tau = 2
FRICTION_SHEETS = (
    ("Fig. 2 sheet, mu = 0.32", Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104,
                                                    r_ind=1e-3, mu=0.32).problem(),
     (12.0, 18.0)),
    ("a/l_g = 33.5, x0 = 0.32, tau = 2", Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0),
     (16.0, 22.0)))
#: the radial resolutions of check 7
FRICTION_N_IN = (DEFAULTS.n_in, 96)
#: and of its bifurcations
FRICTION_BIF_N_IN = (DEFAULTS.n_in, 80)


#: check 7a's floors.  Newton stops at an update of 1e-10 of the unknowns;
#: the punch force (third derivatives) carries that into F at n_in = 96 as a
#: few 1e-8 (the same states by two Newton paths: 1.4e-8 and 3.1e-8 against
#: basestates), and into the energy identity as up to 2e-6 (3e-7 and 6e-7)
FRICTION_FLOOR = 1e-7
IDENTITY_FLOOR = 3e-6


def friction_rows():
    """Check 7a: the 2-D axisymmetric states with friction against `basestates`
    (partial slip, the loading state, and complete slip) above the slip onset d*,
    with the energy identity F~ = dE/d delta + D."""
    rows = []
    for name, pr, lifts in FRICTION_SHEETS:
        d_star = basestates.slip_onset(pr)
        ref = {(d, slip): basestates.solve(pr.with_(slip=slip), d, N=160)
               for d in lifts for slip in ("partial", "complete")}
        for n in FRICTION_N_IN:
            one = discretisation(pr, 2, DEFAULTS.with_(n_in=n), 1)
            for s in axisymmetric_branch(one, lifts):
                R, F = float(one.unpack(s.q).R[0]), force(one, s.q)
                balance = energy_balance(one, s.q, s.delta)
                gap, D = balance.gap(F), balance.dissipation
                cells = [name, f"{d_star:.3f}", f"{s.delta:g}", str(n)]
                for slip in ("partial", "complete"):
                    r = ref[(s.delta, slip)]
                    cells += [error_cell(abs(x), FRICTION_FLOOR, digits=2)
                              for x in (R / r.X - 1, F / r.F - 1)]
                rows.append(cells + [error_cell(gap, IDENTITY_FLOOR, digits=1),
                                     f"{100 * D / F:.1f} %"])
    return rows


def friction_bifurcation_rows():
    """Check 7b: the 2-D bifurcations with friction against the toolkit's d_w(m)."""
    rows = []
    for name, pr, _ in FRICTION_SHEETS:
        linear = find_threshold(pr, StabilitySettings(table=True))
        d_w = {mt.m: mt.d_w_over_h for mt in linear.modes}
        for m in (linear.m, linear.m + 1):
            cells = [name, str(m), f"{d_w[m]:.5f}"]
            for n in FRICTION_BIF_N_IN:
                b = locate(discretisation(pr, m, DEFAULTS.with_(n_in=n), 2),
                           (0.95 * d_w[m], 1.05 * d_w[m]))
                cells += [f"{b.delta:.5f}", f"{100 * (b.delta / d_w[m] - 1):+.4f} %"]
            rows.append(cells)
    return rows


#: check 8: the strip's compliances s and grids of the 1-D ruck benchmark
RUCK_S = (1e-4, 1e-3, 1e-2)
RUCK_N = (800, 3200)
RUCK_LENGTH = 40.0


def ruck_rows():
    """Check 8: the birth of a ruck in a heavy extensible strip (issue 20's 1-D
    benchmark): the closed-form fold and Maxwell point against the
    complementarity problem solved by SNES VI on a grid."""
    rows = []
    for s in RUCK_S:
        T_star, D_star = ruck.fold(s)
        T_m, D_m = ruck.maxwell(s)
        r = ruck.ruck(T_star)
        cells = [f"{s:g}", f"{T_star:.4f}", f"{D_star:.6g}", f"{r.half_length:.4f}",
                 f"{r.height:.4g}", f"{D_m:.6g}"]
        for n in RUCK_N:
            _, Dn = ruck.numerical_fold(ruck.Strip(RUCK_LENGTH, n), s)
            cells += [f"{Dn:.6g}", _e(abs(Dn / D_star - 1))]
        rows.append(cells)
    return rows


@single_threaded
def render() -> str:
    linear = find_threshold(FIG2, StabilitySettings(table=True))
    ax_rows, (R_ref, F_ref) = axisymmetric_rows()
    br_rows, f_rows = branch_rows(linear)
    fr = FRICTION_SHEETS[0][1]
    fr_linear = find_threshold(fr, StabilitySettings(table=True))
    d = DEFAULTS
    parts = [
        START,
        "Check 1: theta-dependence off (`python -m postbuckling axisymmetric`), Fig. 2 "
        "sheet frictionless (a/l_g = 33.5, r_ind/l_g = 0.32, nu = 0.47), relative "
        f"difference from `basestates` (N = 160: R/l_g = {R_ref[0]}, {R_ref[1]}; "
        f"F~ = {F_ref[0]}, {F_ref[1]} at d/h = 8, 16) against the lifted patch's Chebyshev "
        f"count n_in (n_out = {d.n_out}; the default is n_in = {d.n_in}; errors below the "
        f"rounding floor {FLOOR:.0e} are printed as bounds).",
        "",
        markdown_table(("n_in", "R, d/h = 8", "F, d/h = 8", "R, d/h = 16", "F, d/h = 16"),
                       ax_rows),
        "",
        "Check 2: the zero of the harmonic-m Jacobian on the axisymmetric branch against "
        "`stability threshold` (coupled model, default settings).",
        "",
        markdown_table(("m", "stability d_w(m)/h", "2-D, n_in = 48", "difference",
                        f"2-D, n_in = {d.n_in}", "difference"), bifurcation_rows(linear)),
        "",
        "Check 3: the branch off the bifurcation at the default settings (from n_in = "
        f"{d.n_in}, n_out = {d.n_out}, n_theta = {d.n_theta}, adapting up to n_theta = "
        f"{d.largest_n_theta}, n_in = {d.largest_n_in}; the angular form "
        f"{'with the 3/2 rule' if d.dealias else 'collocated'}): d/h - d_w/h = kappa eps^2 "
        "(eps: amplitude of the bifurcating mode, in h; kappa > 0: supercritical) and "
        "a ~ C (d/h - d_w/h)^p (a: |cos(m theta) coefficient| of w/h on r = 0.9 <R>): p "
        "between the two states off the bifurcation (eps = 0.05, 0.1 h), C the limit of "
        "a / (d/h - d_w/h)^(1/2) at onset; sector events: the folds and bifurcations of "
        "the sector Jacobian (`postbuckling.sector`) up to the last lift (the harmonic "
        "k m of each, and its d/h).",
        "",
        markdown_table(("m", "d_w/h", "supercritical", "kappa", "p", "C", "converged",
                        "sector events"), br_rows),
        "",
        f"Check 4: F(d) on the m* = {linear.m} branch against the axisymmetric state at "
        "the same lift (d in units of the linear d_w), with each state's error indicators "
        "(`postbuckling.indicators`): the energy identity |F~ - dE/d delta| / F~ and the "
        "largest coefficient tail of W and Phi; converged: both within the default "
        f"tolerances (energy_tol = {d.energy_tol:g}, tail_tol = {d.tail_tol:g}; below "
        f"{INDICATOR_FLOOR:.0e}, which they do not reproduce from one path to another, "
        "they are printed as bounds); stable: "
        "every eigenvalue of the sector's stability pencil nearest zero is positive "
        "(`postbuckling.sector`); grid: "
        "n_in, n_out, n_theta of the state (adaptive resolution).",
        "",
        markdown_table(("d/d_w", "d/h", "F~ wrinkled", "F~ axisymmetric", "difference",
                        "a/h", "max - min of w/h", "R/l_g", "energy identity", "tail",
                        "converged", "stable", "grid"), f_rows),
        "",
        "Check 5: stability against every angular perturbation (`postbuckling.bloch`, "
        "docs/postbuckling.md section 7) at axisymmetric states: Bloch block j of the "
        "7-fold period holds the harmonics 7k +- j; the lift where the eigenvalue of "
        "harmonic m' in its block crosses zero against `stability threshold --table`'s "
        f"d_w(m') (n_out = {d.n_out}, n_theta = 2; at n_in = {BLOCH_N_IN[0]} the same lifts "
        "as check 2's sector zeros, the remainder the 2-D radial resolution).",
        "",
        markdown_table(("block j", "harmonic m'", "stability d_w(m')/h",
                        f"2-D, n_in = {BLOCH_N_IN[0]}", "difference",
                        f"2-D, n_in = {BLOCH_N_IN[1]}", "difference"), bloch_rows(linear)),
        "",
        f"Check 6: the branches m* - 1, m*, m* + 1 born at d = {BORN_AT:g} d_w(m): the "
        "lowest eigenvalue of each Bloch block j = 0, 1, ... (and the harmonic of its "
        "mode); stable: every block positive, else the blocks that are not (default grid; "
        "converged: the state's indicators).",
        "",
        markdown_table(BORN_HEADER, born_rows(linear)),
        "",
        f"Check 6b: the same with friction, on the {FRICTION_SHEETS[0][0]} "
        f"(tau = {fr.tau:.4f}, a/l_g = {fr.A:.3f}, complete slip; the toolkit's m* = "
        f"{fr_linear.m}), born at d = {FRICTION_BORN_AT:g} d_w(m); block 1 carries the "
        "friction's net force on the lifted region (docs/postbuckling.md section 9).",
        "",
        markdown_table(BORN_HEADER, born_rows(fr_linear, fr, FRICTION_BORN_AT)),
        "",
        "Check 7: friction (docs/postbuckling.md section 9: the contact region slides "
        "against f = tau / A, complete slip). (a) The axisymmetric 2-D state against "
        "`basestates` (N = 160) at lifts above the slip onset d* (where the partial-slip "
        "loading state is the complete-slip one), relative differences of R and F, and "
        "the energy identity with the friction's dissipation D, |F~ - dE/d delta - D| / "
        f"F~ (n_out = {d.n_out}; below {FRICTION_FLOOR:.0e} and {IDENTITY_FLOOR:.0e} "
        "they are Newton's tolerance carried by the punch force's third derivatives, "
        "printed as bounds).",
        "",
        markdown_table(("sheet", "d*/h", "d/h", "n_in", "R, partial", "F, partial",
                        "R, complete", "F, complete", "energy identity", "D / F~"),
                       friction_rows()),
        "",
        "(b) The zero of the harmonic-m Jacobian on the axisymmetric branch against "
        "`stability threshold` (coupled model, with the moving line's friction jumps, "
        "docs/derivation.md section 4), for the toolkit's m* and m* + 1.",
        "",
        markdown_table(("sheet", "m", "stability d_w(m)/h",
                        f"2-D, n_in = {FRICTION_BIF_N_IN[0]}", "difference",
                        f"2-D, n_in = {FRICTION_BIF_N_IN[1]}", "difference"),
                       friction_bifurcation_rows()),
        "",
        "Check 8: the birth of a ruck (issue 20's 1-D benchmark, `postbuckling.ruck`, "
        "docs/postbuckling.md section 10): a heavy extensible strip (plane strain, small "
        "slopes) on a frictionless plane under end-shortening Delta, lengths over l_ec = "
        "(B / rho g h)^(1/3), s = (L / l_ec)(h / l_ec)^2 / 12 its compliance. Closed "
        "form: rucks exist from the fold Delta* = (9/7) s T* on, T* = (35 MU^3 / 12 s)^(2/9), "
        "MU = 4.4934 (tan MU = MU), and cost less than the flat state from the Maxwell "
        "point Delta_M on; the lifted half-length and height at the fold. Numerical: "
        "the complementarity problem w >= 0, p >= 0, p w = 0 on a uniform grid of the "
        f"strip L = {RUCK_LENGTH:g} l_ec (n intervals on its half), solved by PETSc SNES "
        "`vinewtonrsls` at fixed compression, Delta(T) minimised by Brent. Lee, Le "
        "Gouellec & Vella (2015) report that rucks are born at a finite end-shortening "
        "because of extensibility; their threshold's value is not in the stored copies "
        "of the paper, so the comparison is with this derivation.",
        "",
        markdown_table(("s", "T*", "Delta* / l_ec", "half-length / l_ec", "height / l_ec",
                        "Delta_M / l_ec", f"VI, n = {RUCK_N[0]}", "difference",
                        f"VI, n = {RUCK_N[1]}", "difference"), ruck_rows()),
        END]
    return "\n".join(parts)
