"""Command line for one base state: ``python -m basestates`` (``sheet-basestate``).

The problem is given either by its dimensionless groups or by a sheet in SI
units; :func:`add_problem_arguments` and :func:`problem_from_args` are shared
with the ``stability`` command line.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import json
import sys

from .continuation import solve
from .files import check_output, save
from .jsonable import jsonable
from .lifted import N_BASE_DEFAULT, N_BASE_MAX, N_BASE_MIN, NewtonError
from .state import BASE_TAIL_TOL
from .sheet import MATERIALS, OUTER_CONDITIONS, SLIP_MODES, Problem, Sheet

__all__ = ["main", "add_problem_arguments", "problem_from_args", "parse_float", "fail",
           "parse_args", "EXIT_OK", "EXIT_NOT_CONVERGED", "EXIT_BAD_INPUT", "EXIT_WRITE",
           "EXIT_INTERRUPTED"]

#: exit codes of every command line of the toolkit (README, "Exit codes")
EXIT_OK = 0
EXIT_NOT_CONVERGED = 1          # computed, but not converged (or some scan points failed)
EXIT_BAD_INPUT = 2              # refused before computing: bad input, options, files
EXIT_WRITE = 3                  # computed, but the output file could not be written
EXIT_INTERRUPTED = 130          # Ctrl-C

_DEFAULT = Problem()
#: the defaults of the optional Sheet fields (r_ind, g, mu)
_SHEET = {f.name: f.default for f in dataclasses.fields(Sheet)
          if f.default is not dataclasses.MISSING}
#: the dimensionless options and the Problem field each sets
GROUPS = {"nu": "nu", "x0": "x0", "a_over_lg": "A", "tau": "tau"}


def parse_float(text: str) -> float:
    """A float that also reads 'inf'."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number (use 'inf' for infinity)")


def add_problem_arguments(p: argparse.ArgumentParser, outer: bool = True) -> None:
    """The problem options: the dimensionless groups, or a sheet in SI units.

    Defaults are those of :class:`basestates.Problem`; with a sheet the groups
    follow from it, and giving one of them as well is refused by name.
    """
    d = _DEFAULT
    g = p.add_argument_group("dimensionless problem (used unless a sheet is given)")
    g.add_argument("--nu", type=parse_float, default=None,
                   help=f"Poisson's ratio in (-1, 0.5] (default {d.nu}, or the material's)")
    g.add_argument("--x0", type=parse_float, default=None,
                   help=f"r_ind / l_g (default {d.x0})")
    g.add_argument("--a-over-lg", type=parse_float, default=None,
                   help=f"sheet radius a / l_g, 'inf' allowed (default {d.A})")
    g.add_argument("--tau", type=parse_float, default=None,
                   help=f"relative frictional stress mu a h / l_g^2, Eq. 32 (default {d.tau:g})")
    if outer:
        g.add_argument("--outer", choices=OUTER_CONDITIONS, default=d.outer,
                       help="in-plane condition at R: 'sliding' couples to the frictional "
                            "contact region, 'clamped' is the paper's u_r(R) = 0")
    g.add_argument("--slip", choices=SLIP_MODES, default=d.slip,
                   help="contact region on loading: 'partial' slides in R < r < r* and is "
                        "stuck beyond until r* reaches a (d = d*), 'complete' slides "
                        f"everywhere, as the paper's Sec. V (default {d.slip}; with mu = 0 "
                        "or a/l_g = inf both are complete slip)")
    s = p.add_argument_group("sheet in SI units (replaces the groups above)")
    s.add_argument("--material", choices=sorted(MATERIALS),
                   help="a material of the paper's Table I (sets E, nu, rho, mu; an "
                        "explicit --E, --nu, --rho or --mu overrides it)")
    s.add_argument("--E", type=parse_float, help="Young's modulus [Pa]")
    s.add_argument("--rho", type=parse_float, help="density [kg/m^3]")
    s.add_argument("--h", type=parse_float, help="thickness [m]")
    s.add_argument("--a", type=parse_float, help="sheet radius [m]")
    s.add_argument("--mu", type=parse_float, default=None,
                   help="friction coefficient (default: the material's, else 0)")
    s.add_argument("--r-ind", type=parse_float, default=_SHEET["r_ind"],
                   help=f"indenter radius [m] (default {_SHEET['r_ind']:g})")
    s.add_argument("--g", type=parse_float, default=_SHEET["g"],
                   help=f"gravity [m/s^2] (default {_SHEET['g']:g})")


def sheet_from_args(args, mu=None) -> Sheet | None:
    """The SI sheet of the arguments, or None when only groups were given."""
    if args.material is None and args.E is None:
        return None
    missing = [n for n in ("h", "a") if getattr(args, n) is None]
    if missing:
        raise ValueError("a sheet in SI needs " + ", ".join(f"--{n}" for n in missing)
                         + " (metres)")
    mu = args.mu if mu is None else mu
    if args.material is not None:
        sheet = Sheet.from_material(args.material, h=args.h, a=args.a, r_ind=args.r_ind,
                                    mu=mu, rho=args.rho, g=args.g)
        overrides = {k: getattr(args, k) for k in ("E", "nu") if getattr(args, k) is not None}
        return dataclasses.replace(sheet, **overrides) if overrides else sheet
    missing = [n for n in ("rho",) if getattr(args, n) is None]
    if args.nu is None:
        missing.append("nu")
    if missing:
        raise ValueError("--E needs " + ", ".join(f"--{n}" for n in missing))
    return Sheet(E=args.E, nu=args.nu, rho=args.rho, h=args.h, a=args.a,
                 mu=0.0 if mu is None else mu, r_ind=args.r_ind, g=args.g)


def problem_from_args(args, mu=None) -> tuple[Problem, Sheet | None]:
    """The Problem (and the Sheet, if one was given) of parsed problem options."""
    outer = getattr(args, "outer", _DEFAULT.outer)
    slip = getattr(args, "slip", _DEFAULT.slip)
    sheet = sheet_from_args(args, mu)
    if sheet is not None:
        given = [f"--{k.replace('_', '-')}" for k in ("x0", "a_over_lg", "tau")
                 if getattr(args, k, None) is not None]
        if given:
            raise ValueError(f"{', '.join(given)} cannot be combined with a sheet in SI "
                             "(--material or --E): the sheet sets tau, a/l_g and x0 "
                             "(change --mu, --a, --h or --r-ind instead)")
        return sheet.problem(outer=outer, slip=slip), sheet
    groups = {field: getattr(args, dest) for dest, field in GROUPS.items()
              if getattr(args, dest, None) is not None}
    return Problem(**groups, outer=outer, slip=slip), None


def fail(message: str, code: int = EXIT_BAD_INPUT) -> None:
    """Print ``error: message`` on stderr and exit with ``code``."""
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(code)


def _takes_value(parser: argparse.ArgumentParser, option: str) -> bool:
    for action in parser._actions:
        for sub in getattr(action, "choices", None) or {}:
            if isinstance(action, argparse._SubParsersAction):
                if _takes_value(action.choices[sub], option):
                    return True
        if option in action.option_strings and action.nargs != 0:
            return True
    return False


def parse_args(parser: argparse.ArgumentParser, argv=None):
    """``parser.parse_args`` that accepts a negative number after a space.

    argparse takes ``--h -2.7e-4`` for two options (a number with an exponent
    does not look negative to it), and so a range ``--d-range -2:12:4``; such
    a pair is joined to ``--h=-2.7e-4`` first, so that the value reaches the
    validation that names it.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if (tok.startswith("--") and "=" not in tok and i + 1 < len(argv)
                and argv[i + 1].startswith("-") and _is_number(argv[i + 1])
                and _takes_value(parser, tok)):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return parser.parse_args(out)


def _is_number(text: str) -> bool:
    """A number, or a range / list of numbers ('-2:12:4', '-1,3')."""
    try:
        for part in text.replace(",", ":").split(":"):
            float(part)
        return True
    except ValueError:
        return False


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m basestates",
        description="Axisymmetric base state of a heavy elastic disk lifted at its centre "
                    "by d (Foppl-von Karman, Chebyshev collocation, free detachment radius R).",
        epilog="exit codes: 0 converged, 1 computed but not resolved (raise --N), 2 bad "
               "input, 3 the output file could not be written (the result is printed), "
               "130 interrupted")
    lift = p.add_mutually_exclusive_group(required=True)
    lift.add_argument("--d-over-h", type=parse_float, help="lift d / h (dimensionless)")
    lift.add_argument("--d", type=parse_float, help="lift d [m] (needs a sheet in SI)")
    add_problem_arguments(p)
    p.add_argument("--N", type=int, default=N_BASE_DEFAULT,
                   help=f"Chebyshev points in the lifted disk ({N_BASE_MIN} to "
                        f"{N_BASE_MAX}, default {N_BASE_DEFAULT})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="FILE.csv", help="write the radial profile to this CSV file")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    return p


def _csv_text(state, sheet) -> str:
    prof = state.profile(x_max=None if sheet is None else sheet.A)
    cols = ["x", "W", "slope", "curvature", "sigma_rr", "sigma_tt", "u_r", "region"]
    si = state.to_si(sheet)["profile"] if sheet is not None else None
    buf = io.StringIO()
    buf.write("# base state: x = r/l_g, W = w/h, slope = dW/dx, curvature = d2W/dx2, "
              "sigma in B/(h l_g^2), u_r in h^2/l_g, region 0 lifted 1 contact\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols + (["r_m", "w_m", "sigma_rr_Pa", "sigma_tt_Pa", "u_r_m"] if si else []))
    for i in range(prof.x.size):
        row = [repr(float(getattr(prof, c)[i])) if c != "region" else int(prof.region[i])
               for c in cols]
        if si:
            row += [repr(float(si[k][i])) for k in ("r", "w", "sigma_rr", "sigma_tt", "u_r")]
        w.writerow(row)
    return buf.getvalue()


def main(argv=None) -> int:
    args = parse_args(_parser(), argv)
    try:
        if args.out:
            check_output(args.out, "--out", overwrite=args.overwrite, suffixes=(".csv",))
        problem, sheet = problem_from_args(args)
        if args.d is not None:
            if sheet is None:
                raise ValueError("--d is in metres and needs a sheet (--material or --E ...); "
                                 "use --d-over-h for the dimensionless problem")
            delta = args.d / sheet.h
        else:
            delta = args.d_over_h
        state = solve(problem, delta, N=args.N)
    except NewtonError as exc:                 # computed, did not converge
        fail(str(exc), EXIT_NOT_CONVERGED)
    except ValueError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    out = state.summary()
    if sheet is not None:
        si = state.to_si(sheet)
        out.update(R_m=si["R"], F_N=si["F"], d_m=si["d"], l_g_m=sheet.l_g)
    code = EXIT_OK
    if args.out:
        text = _csv_text(state, sheet)
        code = EXIT_OK if save(args.out, lambda p: p.write_text(text), text) else EXIT_WRITE
    if args.json:
        print(json.dumps(jsonable(out)))
    else:
        print(f"lift d/h = {state.delta:.6g}   ({problem})")
        print(f"  detachment radius R / l_g = {state.X:.10g}")
        print(f"  lift force F / (rho g h l_g^2) = {state.F:.10g}")
        print(f"  sigma_rr(R), sigma_tt(R) = {out['sigma_rr_R']:.6g}, {out['sigma_tt_R']:.6g}"
              "  [B/(h l_g^2)]")
        if sheet is not None:
            print(f"  l_g = {sheet.l_g * 1e3:.4g} mm, R = {out['R_m'] * 1e3:.5g} mm, "
                  f"F = {out['F_N'] * 1e3:.5g} mN")
        print(f"  N = {state.N}, Newton iterations {state.iterations}, residual "
              f"{state.residual:.1e}, Chebyshev tail {state.tail:.1e}, "
              f"converged: {state.converged}")
        if args.out and code == EXIT_OK:
            print(f"  profile written to {args.out}")
    if code:
        return code
    if not state.converged:
        print(f"error: the base state at d/h = {state.delta:g} is not resolved with N = "
              f"{state.N} (Chebyshev tail {state.tail:.1e} > {BASE_TAIL_TOL:g}): raise --N",
              file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK
