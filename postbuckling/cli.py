"""Command line: ``python -m postbuckling`` (installed as ``sheet-postbuckling``).

``follow``: the branch from the axisymmetric state into the m-fold wrinkled
one over a range of lifts, saved step by step (``--out``, HDF5), resumable
(``--resume``), with progress on stderr; ``--json`` prints m, d_w_over_h,
supercritical and the steps; ``--stability`` adds the Bloch stability of
every step and the secondary bifurcations.  ``double``: from a stored
branch that loses stability to period doubling, the m/2-fold branch born
there.  ``stability``: the Bloch stability of one state.  ``axisymmetric``: one axisymmetric state of the
same discretisation (R_over_lg, F_tilde).  Problem options and exit codes
are the toolkit's (README, "Exit codes").
"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace
import math
import os
import sys

from basestates.arguments import GROUPS, SI_ONLY, add_problem_arguments, problem_from_args
from harness.files import OutputError, check_output, save
from harness.jsonable import jsonable
from harness.options import (EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK,
                             EXIT_WRITE, ComputationFailed, computing, fail, parse_args,
                             parse_float, printing_guarded, range_type)

from .axisymmetric import axisymmetric_branch
from .branch import Branch
from .continuation import (check_problem, check_range, check_settings, check_slip, discretisation,
                           follow, reported_step)
from .newton import LiftOff, NewtonError
from .indicators import Indicators, indicators
from .observables import energy, force
from .refine import TOLERANCES as RESOLUTION_TOLERANCES, regrid, resolution_check
from .secondary import along
from .settings import DEFAULTS, HELP, Settings
from .spectra import BACKENDS, stable as all_stable, verdicts
from . import store

__all__ = ["main"]

EXIT_CODES = ("exit codes: 0 done, 1 computed but not converged (the path stopped early "
              "or a step failed), 2 bad input (refused before computing, or a problem outside "
              "the model found on the way), 3 the file could "
              "not be written (the result is printed instead), 130 interrupted (the file "
              "keeps the steps done; --resume continues it)")


RESOLUTION = ("n_in", "n_out", "n_theta")
#: the tolerances of a converged step (postbuckling.indicators)
TOLERANCES = ("energy_tol", "tail_tol")
#: adaptive resolution of follow (the largest grid)
ADAPT = ("n_theta_max", "n_in_max")


def _resolution(p, names=RESOLUTION + TOLERANCES + ADAPT) -> None:
    g = p.add_argument_group("resolution and its tolerances (docs/postbuckling.md section 5)")
    for name in names:      # not set unless given: Settings() holds the defaults
        default = getattr(DEFAULTS, name)
        g.add_argument("--" + name.replace("_", "-"),
                       type=int if name in RESOLUTION + ADAPT else parse_float,
                       default=argparse.SUPPRESS,
                       help=HELP[name] + ("" if default is None else f" (default {default})"))
    if "n_theta" in names:                      # the angular form: only with angular points
        form = g.add_mutually_exclusive_group()
        form.add_argument("--dealias", dest="dealias", action="store_true",
                          default=argparse.SUPPRESS,
                          help=HELP["dealias"] + " (the default; the Bloch blocks stay "
                               "collocated)")
        form.add_argument("--collocate", dest="dealias", action="store_false",
                          default=argparse.SUPPRESS,
                          help="collocation on the n_theta angular points instead of the "
                               "3/2 rule")
    if "n_theta_max" in names:
        g.add_argument("--fixed-grid", action="store_true",
                       help="no adaptive resolution: every state on n_in, n_out, n_theta "
                            "(not with --n-theta-max, --n-in-max)")


def _settings(args) -> Settings:
    given = {name: getattr(args, name) for name in RESOLUTION + TOLERANCES + ADAPT + ("dealias",)
             if hasattr(args, name)}
    if getattr(args, "fixed_grid", False):
        clash = [name for name in ADAPT if given.get(name) is not None]
        if clash:
            raise ValueError("--fixed-grid keeps the grid: it does not go with "
                             + ", ".join("--" + n.replace("_", "-") for n in clash)
                             + " (give one or the other)")
        return Settings(**given).fixed()
    return Settings(**given)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m postbuckling", epilog=EXIT_CODES,
        description="The lifted sheet past the wrinkling threshold: nonlinear 2-D FvK "
                    "states with unilateral contact (m-fold; with friction the contact "
                    "region slides everywhere).")
    sub = p.add_subparsers(dest="command", required=True)
    f = sub.add_parser(
        "follow", help="follow the branch through the m-fold wrinkling bifurcation",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="States at every requested lift d/h: axisymmetric below d_w, "
                    "m-fold wrinkled above (pseudo-arclength from the bifurcation).",
        epilog="example:\n  python -m postbuckling follow --m 7 --nu 0.47 --x0 0.32 "
               "--a-over-lg 33.5 --tau 0 --d-range 12:30:37 --out branch.h5\n" + EXIT_CODES)
    f.add_argument("--m", type=int, required=True, help="number of folds (>= 2)")
    f.add_argument("--d-range", type=range_type("--d-range"), required=True,
                   metavar="START:STOP:COUNT",
                   help="the lifts d/h to report: start:stop:count or a comma list")
    add_problem_arguments(f, outer=False)      # --slip: the lifts below d* (check_slip)
    _resolution(f)
    o = f.add_argument_group("output")
    o.add_argument("--out", metavar="FILE.h5", help="write the branch (HDF5) after every step")
    o.add_argument("--resume", action="store_true", help="continue FILE: keep its steps")
    o.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    o.add_argument("--json", action="store_true", help="print the branch as JSON")
    o.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    o.add_argument("--check-resolution", action="store_true",
                   help="re-solve the last reported state on a finer grid (3/2 n_in and "
                        "n_out, n_theta + 4) and compare F~, a, R_max (tolerances "
                        + ", ".join(f"{k} {v:g}" for k, v in RESOLUTION_TOLERANCES.items())
                        + "); exit 1 if one misses")
    _bloch(f, switch=True)
    f.set_defaults(run=_follow)
    b = sub.add_parser(
        "stability", help="the stability of one state against every angular perturbation",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The state of the m-fold branch at one lift (followed from the "
                    "axisymmetric one) and the eigenvalues nearest zero of each Bloch block "
                    "j = 0 .. floor(m/2) of its linearisation on the whole disk "
                    "(docs/postbuckling.md section 7).",
        epilog="example:\n  python -m postbuckling stability --m 7 --d-over-h 17 --nu 0.47 "
               "--x0 0.32 --a-over-lg 33.5 --tau 0\n" + EXIT_CODES)
    b.add_argument("--m", type=int, default=None,
                   help="number of folds (>= 2; not with --branch, which stores it)")
    b.add_argument("--d-over-h", type=parse_float, required=True,
                   help="the lift d/h (> 0; with --branch one of its steps' lifts)")
    b.add_argument("--branch", metavar="FILE.h5", default=None,
                   help="take the state from a branch stored by follow --out (or by "
                        "double --out FILE.h5: its m/2-fold states) instead of "
                        "following one: its step at --d-over-h on that step's grid (the "
                        "problem, m and the tolerances come from the file); with --n-in, "
                        "--n-out or --n-theta the step is first re-solved at its lift on "
                        "that grid (the others kept), finer or coarser: the blocks' grid "
                        "check")
    add_problem_arguments(b, outer=False)
    _resolution(b)
    _bloch(b, switch=False)
    b.add_argument("--blocks", type=_block_list, default=None, metavar="J,J,...",
                   help="only these Bloch blocks (default: every j = 0 .. floor(m/2)); "
                        "with a subset no verdict on the whole disk is given")
    b.add_argument("--json", action="store_true", help="print the verdicts as JSON")
    b.add_argument("--out", metavar="FILE.json", help="write the verdicts (JSON)")
    b.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    b.set_defaults(run=_stability)
    a = sub.add_parser("axisymmetric", help="one axisymmetric state of the 2-D discretisation")
    a.add_argument("--d-over-h", type=parse_float, required=True, help="the lift d/h (> 0)")
    add_problem_arguments(a, outer=False)
    _resolution(a, ("n_in", "n_out") + TOLERANCES)      # one angular point: no --n-theta
    a.add_argument("--json", action="store_true", help="print the state as JSON")
    a.set_defaults(run=_axisymmetric)
    s2 = sub.add_parser(
        "double", help="the branch born where a stored branch loses stability to period "
                       "doubling (Bloch block j = m/2)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="From a branch stored by `follow --stability --out FILE.h5` whose "
                    "block j = m/2 loses stability: the bifurcation located on the m/2 "
                    "sector, the switch onto the m/2-fold branch it starts (every other "
                    "fold growing), and that branch at the requested lifts "
                    "(docs/postbuckling.md section 7).",
        epilog="example:\n  python -m postbuckling follow --m 6 --nu 0.47 --x0 0.32 "
               "--a-over-lg 20 --tau 0 --d-range 16.4,16.9 --stability --out six.h5\n"
               "  python -m postbuckling double --branch six.h5 --d-range 16.9:17.6:3 "
               "--json\n" + EXIT_CODES)
    s2.add_argument("--branch", required=True, metavar="FILE.h5",
                    help="a branch stored by follow --stability --out")
    s2.add_argument("--d-range", type=range_type("--d-range"), required=True,
                    metavar="START:STOP:COUNT",
                    help="the lifts d/h to report on the new branch")
    s2.add_argument("--n-theta", type=int, default=None,
                    help="angular points of the m/2 sector where the new branch starts "
                         "(default: twice the parent's grid; at least that); the grid then "
                         "adapts as the parent's settings allow, up to twice their largest "
                         "n_theta")
    s2.add_argument("--mirror", choices=("auto", "0", "pi/m"), default="auto",
                    help="the mirror line of the m-fold state that the critical mode "
                         "keeps: theta = 0 or theta = pi/m ('auto', the default: the one "
                         "whose eigenvalue changes sign)")
    s2.add_argument("--json", action="store_true", help="print the new branch as JSON")
    s2.add_argument("--out", metavar="FILE",
                    help="write the new branch: FILE.json (at the end) or FILE.h5 (after "
                         "every step, with its states: --resume continues it, and "
                         "stability --branch FILE.h5 reads its steps)")
    s2.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    s2.add_argument("--resume", action="store_true",
                    help="continue FILE.h5 of the same --branch and options: keep its steps "
                         "and its located bifurcation")
    s2.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    _bloch(s2, switch=True)
    s2.set_defaults(run=_double)
    v = sub.add_parser("validate", help="the README's postbuckling table, recomputed (~1 min)")
    v.add_argument("--write", metavar="README.md",
                   help="replace the table between the markers in this file")
    v.set_defaults(run=_validate)
    return p


#: the largest number of eigenvalues per block
MAX_EIGENVALUES = 50


def _bloch(p, switch: bool) -> None:
    g = p.add_argument_group("Bloch stability (docs/postbuckling.md section 7)")
    if switch:
        g.add_argument("--stability", action="store_true",
                       help="the eigenvalues nearest zero of every Bloch block at every "
                            "reported step, and the secondary bifurcations between steps "
                            "(about 3 s per block and step at the default grid)")
    g.add_argument("--eigenvalues", type=int, default=6,
                   help="eigenvalues per block (default 6)")
    g.add_argument("--backend", choices=BACKENDS, default=BACKENDS[0],
                   help="shift-invert by scipy's ARPACK (default) or SLEPc")


def _check_bloch(args, problem) -> None:
    if getattr(args, "stability", True) is False:
        for name, default in (("eigenvalues", 6), ("backend", BACKENDS[0])):
            if getattr(args, name) != default:
                raise ValueError(f"--{name} applies to the Bloch stability: add --stability "
                                 f"(or drop --{name})")
    if not 1 <= args.eigenvalues <= MAX_EIGENVALUES:
        raise ValueError(f"--eigenvalues {args.eigenvalues}: between 1 and {MAX_EIGENVALUES}")
    if args.backend == "slepc":
        from stability.eigen import SlepcMissing, require_backend
        try:
            require_backend("slepc")
        except SlepcMissing as exc:
            raise ValueError(f"--backend slepc: {exc}") from exc


def _validate(args) -> int:
    from . import validate
    if args.write:                          # checked before computing (~2 min)
        validate.BLOCK.check(args.write)
    with computing():
        table = validate.render()
    if args.write and not validate.BLOCK.save(args.write, table):
        return EXIT_WRITE                   # the table was printed instead
    print(table)
    return EXIT_OK


def _si(sheet, step: dict) -> dict:
    return {"d_m": step["d_over_h"] * sheet.h, "F_N": step["F_tilde"] * sheet.force_unit,
            "R_mean_m": step["R_mean_over_lg"] * sheet.l_g}


def _bloch_text(bloch, m: int) -> list:
    lines = ["Bloch stability: the lowest eigenvalue of each block j (harmonics k m +- j; "
             "the rotation left out), postbuckling.spectra"]
    js = range(m // 2 + 1)
    lines.append(f"{'d/h':>8} " + " ".join(f"{f'j={j}':>10}" for j in js) + f" {'stable':>6}")
    for s in bloch.steps:
        lines.append(f"{s.d_over_h:8.4g} " + " ".join(f"{b.lowest:10.3e}" for b in s.blocks)
                     + f" {'yes' if s.stable else 'no':>6}")
    lines += [f"secondary: {e.describe(m)}" for e in bloch.secondary]
    return lines


def _text(branch: Branch, check=None) -> str:
    lines = []
    if branch.d_w_over_h is None:
        lines.append(f"m = {branch.m}: no bifurcation in d/h = {branch.d_range[0]:g} .. "
                     f"{branch.d_range[-1]:g} (axisymmetric throughout)")
    else:
        kind = "supercritical" if branch.supercritical else "subcritical"
        coef = ("" if branch.amplitude_coefficient is None else
                f", a = {branch.amplitude_coefficient:.4f} (d/h - d_w/h)^(1/2) h at onset, "
                f"exponent {branch.amplitude_exponent:.3f}")
        lines.append(f"m = {branch.m}: the wrinkled branch leaves the axisymmetric one at "
                     f"d_w/h = {branch.d_w_over_h:.6g} ({kind}{coef})")
    t = branch.settings
    lines.append(f"ok: energy identity (E gap) <= {t.energy_tol:g} and coefficient tails "
                 f"<= {t.tail_tol:g} (--energy-tol, --tail-tol), contact conditions hold")
    lines.append("stable: the sector's stability pencil (every harmonic k m, fixed lift) "
                 "has no eigenvalue with a negative real part near zero; lowest: the smallest "
                 "(postbuckling.sector)")
    lines.append(f"{'d/h':>8} {'F~':>10} {'F~ axisym':>10} {'a/h':>8} {'ptp/h':>8} "
                 f"{'R_min':>8} {'R_max':>8} {'its':>4} {'E gap':>8} {'tail':>8} {'ok':>3} "
                 f"{'stable':>6} {'lowest':>9} {'grid':>6}")
    for s in branch.steps:
        ok = "yes" if s.converged and s.feasible else "no"
        lines.append(f"{s.d_over_h:8.4g} {s.F_tilde:10.5g} {s.F_axisymmetric:10.5g} "
                     f"{s.amplitude_over_h:8.4f} {s.peak_to_peak_over_h:8.4f} "
                     f"{s.R_min_over_lg:8.4f} {s.R_max_over_lg:8.4f} {s.iterations:4d} "
                     f"{s.energy_gap:8.1e} {max(s.radial_tail, s.angular_tail):8.1e} {ok:>3} "
                     f"{'yes' if s.stable else 'no':>6} {s.sector_lowest:9.2e} "
                     f"{f'{s.n_in}/{s.n_theta}':>6}")
    for e in branch.events:
        lines.append(f"event: {e.describe(branch.m)}")
    if branch.bloch is not None:
        lines += _bloch_text(branch.bloch, branch.m)
    if check is not None:
        lines.append(f"resolution check at d/h = {branch.steps[-1].d_over_h:g} against n_in = "
                     f"{check.n_in}, n_out = {check.n_out}, n_theta = {check.n_theta}: " + (
                         f"F~ {check.force_change:.1e}, a {check.amplitude_change:.1e}, R_max "
                         f"{check.R_max_change:.1e}" if check.solved else
                         "Newton did not converge on the finer grid"))
    if branch.message:
        lines.append(f"stopped: {branch.message}")
    return "\n".join(lines)


def _json(branch: Branch, sheet, check=None) -> str:
    d = branch.to_dict()
    if branch.bloch is not None:
        by_lift = {b.d_over_h: b for b in branch.bloch.steps}
        for step in d["steps"]:           # a resumed record may cover fewer steps
            b = by_lift.get(step["d_over_h"])
            if b is None:
                continue
            step.update({k: v for k, v in b.to_dict().items()
                         if k not in ("d_over_h", "wrinkled", "stable")})
            step["bloch_stable"] = b.stable
        d["secondary"] = [e.to_dict() for e in branch.bloch.secondary]
        d["bloch"] = {"eigenvalues": branch.bloch.k, "backend": branch.bloch.backend}
    if check is not None:
        d["resolution_check"] = dict(check.to_dict(), d_over_h=branch.steps[-1].d_over_h,
                                     tolerances=RESOLUTION_TOLERANCES)
    if sheet is not None:
        for step in d["steps"]:
            step["si"] = _si(sheet, step)
    return json.dumps(jsonable(d), indent=1)


def _resumed(args, read, suffixes=store.SUFFIXES):
    """What --resume continues (``read`` of --out), checked before computing:
    None without --resume, after checking that --out may be written."""
    if not args.resume:
        if args.out:
            check_output(args.out, overwrite=args.overwrite, suffixes=suffixes)
        return None
    if not args.out:
        raise ValueError("--resume needs --out FILE.h5 (the file to continue)")
    if args.overwrite:
        raise ValueError("--resume continues FILE, --overwrite replaces it: give one")
    path = check_output(args.out, overwrite=True, suffixes=store.SUFFIXES)
    if not path.exists():
        raise OutputError(f"--resume: {args.out!r} does not exist (drop --resume to "
                          "start it)")
    return read(path)


def _saver(out, write):
    """on_step(partial) that rewrites the HDF5 file ``out`` after every step
    (nothing when ``out`` is None or not HDF5); a failed write warns once and
    the computation goes on (the end says what happened)."""
    unsaved = []

    def on_step(partial):
        if out and not unsaved and out.lower().endswith(store.SUFFIXES):
            try:
                write(out, partial)
            except OSError as exc:
                unsaved.append(exc)
                print(f"warning: --out {out!r} could not be written ({exc}); "
                      "computing on", file=sys.stderr)
    return on_step


def _follow(args) -> int:
    problem, sheet = problem_from_args(args)
    settings = _settings(args)
    check_problem(problem, args.m)
    check_settings(settings)
    check_slip(problem, check_range(args.d_range))
    _check_bloch(args, problem)
    resume = _resumed(args, store.read)
    bar = None
    if not args.no_progress:
        from tqdm import tqdm
        bar = tqdm(total=len(args.d_range), desc=f"m = {args.m}", unit="lift",
                   file=sys.stderr)

    def progress(n):
        if bar is not None:
            bar.n = n
            bar.refresh()

    on_step = _saver(args.out, store.write)
    try:
        with computing():
            branch = follow(problem, args.m, args.d_range, settings, progress=progress,
                            on_step=on_step, resume=resume)
    finally:
        if bar is not None:
            bar.close()
    if resume is not None and resume.bloch is not None and not args.stability:
        branch = replace(branch, bloch=resume.bloch)     # kept: its steps are this branch's
    if args.stability and branch.steps:
        bar = None
        if not args.no_progress:
            from tqdm import tqdm
            bar = tqdm(total=len(branch.steps), desc="Bloch blocks", unit="step",
                       file=sys.stderr)
        try:
            with computing():
                tick = None if bar is None else (lambda n: (setattr(bar, "n", n),
                                                            bar.refresh()))
                bloch = along(branch, args.eigenvalues, args.backend, progress=tick)
        finally:
            if bar is not None:
                bar.close()
        branch = replace(branch, bloch=bloch)
    check = None
    if args.check_resolution and branch.steps:
        last = branch.steps[-1]
        with computing():
            check = resolution_check(branch.grid(last), last.q, last.d_over_h, settings)
    text = _json(branch, sheet, check) if args.json else _text(branch, check)
    if args.out and not save(args.out, lambda tmp: store.create(tmp, branch), text):
        return EXIT_WRITE
    print(text)
    missed = check.failed() if check is not None else []
    for name, value, tol in missed:
        print(f"error: the resolution check at d/h = {branch.steps[-1].d_over_h:g} failed: "
              + (f"{name} {value:.1e} > {tol:g}" if value is not None else
                 "Newton did not converge on the finer grid")
              + " (raise --n-theta and --n-in)", file=sys.stderr)
    if branch.converged and not missed:
        return EXIT_OK
    if not branch.complete:
        print(f"error: the branch is not complete: {branch.message}", file=sys.stderr)
    for d, failed in branch.unresolved():
        print(f"error: the state at d/h = {d:g} is not resolved: " + "; ".join(
            f"{name} {value:.1e} > {tol:g} ({remedy})" for name, value, tol, remedy in failed),
            file=sys.stderr)
    for s in branch.steps:
        if not s.feasible:
            print(f"error: the state at d/h = {s.d_over_h:g} fails the contact checks",
                  file=sys.stderr)
    return EXIT_NOT_CONVERGED


def _block_list(text: str) -> tuple:
    """'0,1,3' -> (0, 1, 3): Bloch indices, each once (checked against m later)."""
    try:
        blocks = tuple(int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: Bloch indices j separated by commas, "
                                         "e.g. 1 or 0,2") from None
    if len(set(blocks)) != len(blocks):
        raise argparse.ArgumentTypeError(f"{text!r}: each block once")
    return blocks


#: the options that --branch takes from the stored file (the grid options
#: RESOLUTION re-solve the stored step instead: :func:`_regridded`)
_FROM_BRANCH = tuple((d, "--" + d.replace("_", "-")) for d in (
    ("m",) + tuple(GROUPS) + ("slip", "material", "E") + SI_ONLY
    + TOLERANCES + ADAPT)) + (("dealias", "--dealias / --collocate"),
                              ("fixed_grid", "--fixed-grid"))


def _read_branch(name: str, how: str, read=store.read) -> Branch:
    """The branch stored at --branch ``name`` (refused by name if it is not one;
    ``how``: the command that writes one; ``read``: store.read, or
    store.read_states for any file of stored states)."""
    path = check_output(name, "--branch", overwrite=True, suffixes=store.SUFFIXES)
    if not path.exists():
        raise ValueError(f"--branch {name!r} does not exist (write it with {how})")
    return read(path)


def _given(args, dest: str) -> bool:
    """Was the option given? (The resolution options are unset unless given;
    the others default to None, or False for a switch.)"""
    if dest in RESOLUTION + TOLERANCES + ADAPT + ("dealias",):
        return hasattr(args, dest)
    return getattr(args, dest, None) not in (None, False)


def _stored_state(args):
    """(branch, step, sheet, grid) of ``stability --branch``: the stored step at
    --d-over-h, and the grid to re-solve it on (:func:`_new_grid`; None: its own)."""
    given = [flag for dest, flag in _FROM_BRANCH if _given(args, dest)]
    if given:
        raise ValueError(f"{', '.join(given)}: with --branch the problem, m and the "
                         "tolerances come from the stored file (drop them, or drop --branch; "
                         "--n-in, --n-out, --n-theta re-solve the stored step on another "
                         "grid)")
    branch = _read_branch(args.branch, "follow --out or double --out FILE.h5",
                          store.read_states)
    lifts = [s.d_over_h for s in branch.steps]
    hit = [s for s in branch.steps
           if abs(s.d_over_h - args.d_over_h) <= 1e-9 * max(1.0, abs(args.d_over_h))]
    if not hit:
        have = (f"{len(lifts)} steps, d/h = " + ", ".join(f"{d:g}" for d in lifts)
                if lifts else "no steps")
        raise ValueError(f"--d-over-h {args.d_over_h:g}: --branch {args.branch!r} has no step "
                         f"at that lift ({have}); give one of them")
    s = hit[0]
    grid = _new_grid(args, branch, s)
    return branch, s, None, grid


def _new_grid(args, branch: Branch, s):
    """The grid that --n-in / --n-out / --n-theta ask the stored step s to be
    re-solved on (None when none is given), checked before anything is computed."""
    want = {name: getattr(args, name) for name in RESOLUTION if hasattr(args, name)}
    if not want:
        return None
    flags = ", ".join("--" + name.replace("_", "-") for name in want)
    if not s.wrinkled:
        raise ValueError(f"{flags}: the step at d/h = {s.d_over_h:g} is axisymmetric, whose "
                         "blocks are the linear toolkit's harmonics: re-solve a wrinkled "
                         "step (or follow afresh with these options, without --branch)")
    stored = branch.grid(s)
    new = {name: want.get(name, getattr(stored, name)) for name in RESOLUTION}
    Settings(**new)                               # the grid's limits, named
    if new["n_theta"] < 2:
        raise ValueError(f"--n-theta {new['n_theta']}: one angular point is the axisymmetric "
                         "grid; a wrinkled state needs n_theta >= 2")
    if all(new[name] == getattr(stored, name) for name in RESOLUTION):
        raise ValueError(f"{flags}: the stored step is on that grid already "
                         f"({stored.n_in}/{stored.n_out}/{stored.n_theta}); give another "
                         "grid, or drop them")
    return replace(stored, **new)


def _regridded(branch: Branch, s, grid):
    """(step, check): the stored step s re-solved on ``grid`` at its lift
    (postbuckling.refine.regrid), reported with its own indicators against
    the branch's tolerances (F_axisymmetric is the stored step's), and the
    changes of F~, a and R_max from the stored grid."""
    sol, check = regrid(branch.grid(s), s.q, s.d_over_h, grid, branch.settings)
    if sol is None:
        raise ComputationFailed(
            f"the step at d/h = {s.d_over_h:g} did not converge on the grid "
            f"{grid.n_in}/{grid.n_out}/{grid.n_theta} from its state on "
            f"{s.n_in}/{s.n_out}/{s.n_theta} (Newton from the interpolated state; choose a "
            "grid nearer the stored one)")
    return reported_step(grid, sol, True, branch.settings, s.F_axisymmetric), check


def _followed_state(args):
    """(branch, step, sheet, None) of ``stability --m M ...``: the branch followed to
    --d-over-h (on the grid its settings give: nothing to re-solve)."""
    problem, sheet = problem_from_args(args)
    if args.m is None:
        raise ValueError("--m is required (the number of folds), unless --branch gives the "
                         "state")
    check_problem(problem, args.m)
    settings = _settings(args)
    check_settings(settings)
    _check_bloch(args, problem)
    check_slip(problem, [args.d_over_h])
    _check_blocks(args, args.m)
    _check_out(args)
    with computing():
        branch = follow(problem, args.m, [args.d_over_h], settings)
    if not branch.steps:
        raise ComputationFailed(f"no state at d/h = {args.d_over_h:g}: {branch.message}")
    return branch, branch.steps[-1], sheet, None


def _check_blocks(args, m: int) -> None:
    if args.blocks is not None:
        bad = [j for j in args.blocks if not 0 <= j <= m // 2]
        if bad:
            raise ValueError(f"--blocks {','.join(map(str, args.blocks))}: j = "
                             f"{', '.join(map(str, bad))} outside 0 .. floor(m/2) = {m // 2} "
                             f"for m = {m}")


def _check_out(args) -> None:
    if args.out:
        check_output(args.out, overwrite=args.overwrite, suffixes=(".json",))
    elif args.overwrite:
        raise ValueError("--overwrite applies to --out: give --out FILE.json (or drop "
                         "--overwrite)")


def _stability(args) -> int:
    if not (math.isfinite(args.d_over_h) and args.d_over_h > 0):
        raise ValueError(f"--d-over-h {args.d_over_h:g}: the lift must be finite and > 0")
    if args.branch is not None:
        branch, s, sheet, grid = _stored_state(args)
        _check_bloch(args, branch.problem)
        _check_blocks(args, branch.m)
        _check_out(args)
    else:
        branch, s, sheet, grid = _followed_state(args)
    m = branch.m
    stored, check = s, None
    with computing():
        if grid is not None:
            s, check = _regridded(branch, stored, grid)
        blocks = verdicts(branch.grid(s), s.q, s.d_over_h, args.eigenvalues, args.backend,
                          blocks=args.blocks)
    every = args.blocks is None or sorted(args.blocks) == list(range(m // 2 + 1))
    stable = all_stable(blocks) if every else None
    ok = s.converged and s.feasible
    out = {"m": m, "d_over_h": s.d_over_h, "d_w_over_h": branch.d_w_over_h,
           "wrinkled": s.wrinkled, "converged": ok, "stable": stable,
           "blocks_computed": [b.j for b in blocks],
           "bloch_min": [b.lowest for b in blocks],
           "bloch_harmonic": [b.harmonic for b in blocks],
           "rotation": next((b.rotation for b in blocks if b.j == 0), None),
           "blocks": [b.to_dict() for b in blocks],
           "eigenvalues": args.eigenvalues, "backend": args.backend,
           "source": args.branch or "followed", "state": s.to_dict(),
           "regrid": None if check is None else dict(
               check.to_dict(), stored_grid=[stored.n_in, stored.n_out, stored.n_theta])}
    if sheet is not None:
        out["si"] = _si(sheet, s.to_dict())
    as_json = json.dumps(jsonable(out), indent=1)
    text = as_json if args.json else _stability_text(out, s, m, every)
    if args.out and not save(args.out, lambda tmp: _write_text(tmp, as_json), text):
        return EXIT_WRITE
    print(text)
    if not ok:
        failed = Indicators(s.energy_gap, s.radial_tail, s.angular_tail).failed(branch.settings)
        why = "; ".join(f"{name} {value:.1e} > {tol:g} ({remedy})"
                        for name, value, tol, remedy in failed)
        print(f"error: the state at d/h = {s.d_over_h:g} is not resolved"
              + (f": {why}" if why else ": it fails the contact checks"), file=sys.stderr)
        return EXIT_NOT_CONVERGED
    if args.branch is None and not branch.complete:
        print(f"error: the branch is not complete: {branch.message}", file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK


def _stability_text(out: dict, s, m: int, every: bool) -> str:
    kind = "wrinkled" if s.wrinkled else "axisymmetric"
    if every:
        verdict = ("stable against every angular perturbation" if out["stable"]
                   else "unstable")
    else:
        verdict = (f"given for blocks j = {', '.join(map(str, out['blocks_computed']))} only "
                   "(no verdict on the whole disk)")
    lines = [f"m = {m}, d/h = {s.d_over_h:g}: the {kind} state (F~ = {s.F_tilde:.6g}, "
             f"a/h = {s.amplitude_over_h:.4f}; grid {s.n_in}/{s.n_out}/{s.n_theta}) is "
             f"{verdict}",
             f"{'j':>3} {'lowest':>12} {'harmonic':>8} {'stable':>6}   mode tails "
             "(radial, angular)"]
    for b in out["blocks"]:
        lines.append(f"{b['j']:3d} {b['lowest']:12.5e} {b['harmonic']:8d} "
                     f"{'yes' if b['lowest'] > 0 else 'no':>6}   "
                     f"{b['mode_tails'][0]:.1e}, {b['mode_tails'][1]:.1e}")
    if out["rotation"] is not None:
        lines.append(f"rotation mode (j = 0, left out): eigenvalue {out['rotation']:.1e} "
                     "(zero in the continuous problem: the angular aliasing)")
    if out["regrid"] is not None:
        g, r = out["regrid"]["stored_grid"], out["regrid"]
        lines.append(f"re-solved from the stored grid {g[0]}/{g[1]}/{g[2]}: F~ changed by "
                     f"{r['force_change']:.1e}, a by {r['amplitude_change']:.1e}, R_max by "
                     f"{r['R_max_change']:.1e} (relative)")
    return "\n".join(lines)


def _double(args) -> int:
    from .switching import check, check_resume, follow_secondary, with_stability
    branch = _read_branch(args.branch, "follow --stability --out")
    resume = _resumed(args, store.read_secondary, (".json",) + store.SUFFIXES)
    d_range = check_range(args.d_range)
    if branch.bloch is None:
        raise ValueError(f"--branch {args.branch!r} has no Bloch stability: write it with "
                         "follow ... --stability --out")
    doubling = [e for e in branch.bloch.secondary if 2 * e.bloch == branch.m
                and e.kind == "loses"]
    if not doubling:
        found = ", ".join(f"j = {e.bloch} ({e.kind})" for e in branch.bloch.secondary) or "none"
        raise ValueError(f"--branch {args.branch!r}: no loss of stability in block j = m/2 "
                         f"= {branch.m / 2:g} on its {branch.m}-fold branch (its secondary "
                         f"bifurcations: {found}); period doubling needs one")
    rotate = {"auto": None, "0": False, "pi/m": True}[args.mirror]
    check(branch, doubling[0], args.n_theta)
    if resume is not None:
        check_resume(resume, branch, doubling[0], d_range, rotate, args.n_theta)
    _check_bloch(args, branch.problem)
    bar = None
    if not args.no_progress:
        from tqdm import tqdm
        bar = tqdm(total=len(d_range), desc=f"{branch.m} -> {branch.m // 2}-fold", unit="lift",
                   file=sys.stderr)
    tick = None if bar is None else (lambda n: (setattr(bar, "n", n), bar.refresh()))
    try:
        with computing():
            sb = follow_secondary(branch, doubling[0], d_range, rotate=rotate,
                                  n_theta=args.n_theta, progress=tick,
                                  on_step=_saver(args.out, store.write_secondary),
                                  resume=resume)
            if args.stability and sb.steps:
                if bar is not None:
                    bar.reset(total=len(sb.steps))
                    bar.set_description(f"{sb.symmetry}-fold Bloch stability")
                sb = with_stability(sb, args.eigenvalues, args.backend, progress=tick)
            elif resume is not None and resume.bloch is not None:
                sb = replace(sb, bloch=resume.bloch)    # kept: its steps are this branch's
    finally:
        if bar is not None:
            bar.close()
    as_json = json.dumps(jsonable(sb.to_dict()), indent=1)
    text = as_json if args.json else _double_text(sb)
    h5 = args.out is not None and args.out.lower().endswith(store.SUFFIXES)
    write = (lambda tmp: store.create_secondary(tmp, sb)) if h5 else (
        lambda tmp: _write_text(tmp, as_json))
    if args.out and not save(args.out, write, text):
        return EXIT_WRITE
    print(text)
    unresolved = [s for s in sb.steps if not (s.converged and s.feasible)]
    if sb.complete and not unresolved:
        return EXIT_OK
    if not sb.complete:
        why = sb.message or "the requested lifts were not reached"
        print(f"error: the {sb.symmetry}-fold branch is not complete: {why}", file=sys.stderr)
    for s in unresolved:
        print(f"error: the state at d/h = {s.d_over_h:g} is not resolved (energy identity "
              f"{s.energy_gap:.1e}, tails {max(s.radial_tail, s.angular_tail):.1e}: raise "
              "--n-theta)", file=sys.stderr)
    return EXIT_NOT_CONVERGED


def _write_text(path, text: str) -> None:
    with open(path, "w") as f:
        f.write(text + "\n")


def _double_text(sb) -> str:
    kind = "supercritical" if sb.supercritical else "subcritical"
    parity = "theta = pi/m" if sb.rotate else "theta = 0"
    lines = [f"the {sb.m}-fold branch doubles its period at d/h = {sb.d_over_h:.7g}: "
             f"harmonic {sb.harmonic}, mirror line kept at {parity}, {kind} "
             f"(d - d_s = {sb.pitchfork:.4g} eps^2 h); the {sb.symmetry}-fold branch from "
             f"the grid {sb.grid.n_in}/{sb.grid.n_out}/{sb.grid.n_theta}",
             f"{'d/h':>8} {'F~':>10} {'a/h':>8} {'R_min':>8} {'R_max':>8} {'E gap':>8} "
             f"{'tail':>8} {'ok':>3} {'stable':>6} {'lowest':>9} {'grid':>12}"]
    for s in sb.steps:
        ok = "yes" if s.converged and s.feasible else "no"
        lines.append(f"{s.d_over_h:8.4g} {s.F_tilde:10.5g} {s.amplitude_over_h:8.4f} "
                     f"{s.R_min_over_lg:8.4f} {s.R_max_over_lg:8.4f} {s.energy_gap:8.1e} "
                     f"{max(s.radial_tail, s.angular_tail):8.1e} {ok:>3} "
                     f"{'yes' if s.stable else 'no':>6} {s.sector_lowest:9.2e} "
                     f"{f'{s.n_in}/{s.n_out}/{s.n_theta}':>12}")
    for e in sb.events:
        lines.append(f"event: {e.describe(sb.symmetry)}")
    if sb.bloch is not None:
        lines += _bloch_text(sb.bloch, sb.symmetry)
    if sb.message:
        lines.append(f"stopped: {sb.message}")
    return "\n".join(lines)


def _axisymmetric(args) -> int:
    problem, sheet = problem_from_args(args)
    check_problem(problem, 2)
    if not (math.isfinite(args.d_over_h) and args.d_over_h > 0):
        raise ValueError(f"--d-over-h {args.d_over_h:g}: the lift must be finite and > 0")
    check_slip(problem, [args.d_over_h])
    settings = _settings(args)
    one = discretisation(problem, 2, settings, 1)
    with computing():
        s = axisymmetric_branch(one, [args.d_over_h])[0]
    R = float(one.unpack(s.q).R[0])
    F = force(one, s.q)
    ind = indicators(one, s.q, s.delta, F)
    failed = ind.failed(settings)
    out = {"d_over_h": args.d_over_h, "R_over_lg": R, "F_tilde": F,
           "energy": energy(one, s.q, s.delta), "iterations": s.iterations,
           "energy_gap": ind.energy_gap, "radial_tail": ind.radial_tail,
           "converged": not failed,
           "tolerances": {"energy_gap": settings.energy_tol, "radial_tail": settings.tail_tol},
           "n_in": settings.n_in, "n_out": settings.n_out}
    if sheet is not None:
        out["si"] = {"d_m": args.d_over_h * sheet.h, "R_m": R * sheet.l_g,
                     "F_N": out["F_tilde"] * sheet.force_unit}
    if args.json:
        print(json.dumps(jsonable(out), indent=1))
    else:
        print(f"d/h = {args.d_over_h:g}: R/l_g = {R:.8g}, F~ = {out['F_tilde']:.8g} "
              f"(n_in = {settings.n_in}, n_out = {settings.n_out}; energy identity "
              f"{ind.energy_gap:.1e}, radial tail {ind.radial_tail:.1e})")
    if failed:
        print(f"error: the state at d/h = {args.d_over_h:g} is not resolved: " + "; ".join(
            f"{name} {value:.1e} > {tol:g} ({remedy.replace('--n-theta and ', '')})"
            for name, value, tol, remedy in failed), file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK


@printing_guarded
def main(argv=None) -> int:
    args = parse_args(_parser(), argv)
    try:
        return args.run(args)
    except (NewtonError, LiftOff, ComputationFailed) as exc:   # computed: no state
        fail(str(exc), EXIT_NOT_CONVERGED)
    except ValueError as exc:
        fail(str(exc), EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        out = getattr(args, "out", None)
        kept = out is not None and os.path.exists(out)
        print("interrupted" + (f": {out} keeps the steps done (--resume continues it)"
                               if kept else ": nothing was saved"), file=sys.stderr)
        return EXIT_INTERRUPTED
