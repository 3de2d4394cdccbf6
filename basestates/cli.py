"""Command line for one base state: ``python -m basestates`` (``sheet-basestate``).

The problem is given either by its dimensionless groups or by a sheet in SI
units (``basestates.arguments``, shared by every command line).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import sys

from harness.files import check_output, save
from harness.jsonable import jsonable
from harness.options import (EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK, EXIT_WRITE,
                             ComputationFailed, computing, fail, parse_args, parse_float,
                             printing_guarded)

from .arguments import add_problem_arguments, problem_from_args
from .continuation import check_lift, solve
from .lifted import N_BASE_DEFAULT, N_BASE_MAX, N_BASE_MIN, NewtonError, check_points
from .state import BASE_TAIL_TOL

__all__ = ["main"]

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


@printing_guarded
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
        check_lift(delta)                  # validated before computing (exit 2)
        check_points(args.N)
        with computing():
            state = solve(problem, delta, N=args.N)
    except (NewtonError, ComputationFailed) as exc:     # computed, no resolved state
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
