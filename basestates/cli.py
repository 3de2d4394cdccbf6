"""Command line for one base state: ``python -m basestates`` (``sheet-basestate``).

The problem is given either by its dimensionless groups or by a sheet in SI
units; :func:`add_problem_arguments` and :func:`problem_from_args` are shared
with the ``stability`` command line.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import sys

from .continuation import solve
from .jsonable import jsonable
from .lifted import N_BASE_DEFAULT, NewtonError
from .sheet import MATERIALS, OUTER_CONDITIONS, Problem, Sheet

__all__ = ["main", "add_problem_arguments", "problem_from_args", "parse_float", "fail"]


def parse_float(text: str) -> float:
    """A float that also reads 'inf'."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number (use 'inf' for infinity)")


def add_problem_arguments(p: argparse.ArgumentParser, outer: bool = True) -> None:
    g = p.add_argument_group("dimensionless problem (used unless a sheet is given)")
    g.add_argument("--nu", type=parse_float, default=None,
                   help="Poisson's ratio in (-1, 0.5] (default 0.47, or the material's)")
    g.add_argument("--x0", type=parse_float, default=0.3, help="r_ind / l_g (default 0.3)")
    g.add_argument("--a-over-lg", type=parse_float, default=math.inf,
                   help="sheet radius a / l_g, 'inf' allowed (default inf)")
    g.add_argument("--tau", type=parse_float, default=0.0,
                   help="relative frictional stress mu a h / l_g^2, Eq. 32 (default 0)")
    if outer:
        g.add_argument("--outer", choices=OUTER_CONDITIONS, default="sliding",
                       help="in-plane condition at R: 'sliding' couples to the frictional "
                            "contact region, 'clamped' is the paper's u_r(R) = 0")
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
    s.add_argument("--r-ind", type=parse_float, default=1e-3,
                   help="indenter radius [m] (default 1e-3)")
    s.add_argument("--g", type=parse_float, default=9.81, help="gravity [m/s^2] (default 9.81)")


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
    outer = getattr(args, "outer", "sliding")
    sheet = sheet_from_args(args, mu)
    if sheet is not None:
        return sheet.problem(outer=outer), sheet
    nu = 0.47 if args.nu is None else args.nu
    return Problem(nu=nu, x0=args.x0, A=args.a_over_lg, tau=args.tau, outer=outer), None


def fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m basestates",
        description="Axisymmetric base state of a heavy elastic disk lifted at its centre "
                    "by d (Foppl-von Karman, Chebyshev collocation, free detachment radius R).")
    lift = p.add_mutually_exclusive_group(required=True)
    lift.add_argument("--d-over-h", type=parse_float, help="lift d / h (dimensionless)")
    lift.add_argument("--d", type=parse_float, help="lift d [m] (needs a sheet in SI)")
    add_problem_arguments(p)
    p.add_argument("--N", type=int, default=N_BASE_DEFAULT,
                   help=f"Chebyshev points in the lifted disk (default {N_BASE_DEFAULT})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", help="write the radial profile to this CSV file")
    return p


def _write_csv(path, state, sheet):
    prof = state.profile(x_max=None if sheet is None else sheet.A)
    cols = ["x", "W", "slope", "curvature", "sigma_rr", "sigma_tt", "u_r", "region"]
    si = state.to_si(sheet)["profile"] if sheet is not None else None
    with open(path, "w", newline="") as fh:
        fh.write("# base state: x = r/l_g, W = w/h, slope = dW/dx, curvature = d2W/dx2, "
                 "sigma in B/(h l_g^2), u_r in h^2/l_g, region 0 lifted 1 contact\n")
        w = csv.writer(fh)
        header = cols + (["r_m", "w_m", "sigma_rr_Pa", "sigma_tt_Pa", "u_r_m"] if si else [])
        w.writerow(header)
        for i in range(prof.x.size):
            row = [repr(float(getattr(prof, c)[i])) if c != "region" else int(prof.region[i])
                   for c in cols]
            if si:
                row += [repr(float(si[k][i])) for k in ("r", "w", "sigma_rr", "sigma_tt", "u_r")]
            w.writerow(row)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        problem, sheet = problem_from_args(args)
        if args.d is not None:
            if sheet is None:
                raise ValueError("--d is in metres and needs a sheet (--material or --E ...); "
                                 "use --d-over-h for the dimensionless problem")
            delta = args.d / sheet.h
        else:
            delta = args.d_over_h
        state = solve(problem, delta, N=args.N)
    except (ValueError, NewtonError) as exc:
        fail(str(exc))
    out = state.summary()
    if sheet is not None:
        si = state.to_si(sheet)
        out.update(R_m=si["R"], F_N=si["F"], d_m=si["d"], l_g_m=sheet.l_g)
    if args.out:
        _write_csv(args.out, state, sheet)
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
        if args.out:
            print(f"  profile written to {args.out}")
    return 0 if state.converged else 1
