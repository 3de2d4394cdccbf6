"""Command line: ``python -m stability`` (installed as ``sheet-stability``).

Subcommands: ``threshold`` (one wrinkling threshold), ``validate`` (the
README's validation table, recomputed), ``scan``, ``fit`` and ``map``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

from basestates.cli import add_problem_arguments, fail, problem_from_args
from basestates.lifted import NewtonError

from .eigen import BACKENDS, SlepcMissing
from .operator import MODELS

__all__ = ["main", "parse_modes"]


def parse_modes(text: str) -> tuple[int, ...]:
    """'3:14' (inclusive) or '5,6,7'."""
    try:
        if ":" in text:
            a, b = (int(t) for t in text.split(":"))
            return tuple(range(a, b + 1))
        return tuple(int(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--modes {text!r}: give 'first:last' or a comma list")


def add_solver_arguments(p):
    g = p.add_argument_group("solver")
    g.add_argument("--model", choices=MODELS, default="coupled",
                   help="'coupled' (full linearisation, default) or 'paper' (Eq. 29)")
    g.add_argument("--backend", choices=BACKENDS, default="dense",
                   help="eigen solver: dense QZ (default), sparse ARPACK, slepc")
    g.add_argument("--N", type=int, default=48, help="Chebyshev points of the mode (default 48)")
    g.add_argument("--N-base", type=int, default=96,
                   help="Chebyshev points of the base state (default 96)")
    g.add_argument("--modes", type=parse_modes, default=tuple(range(2, 15)),
                   help="azimuthal wavenumbers, 'first:last' or a list (default 2:14)")
    g.add_argument("--no-check", action="store_true",
                   help="skip the 3N/2 resolution check of the threshold")


def _threshold_parser(sub):
    p = sub.add_parser("threshold", help="wrinkling threshold m*, d_w of one sheet",
                       description="Wrinkling threshold: the first mode m* to go unstable "
                                   "as the lift d grows, d_w / h, and the per-mode d_w(m).")
    add_problem_arguments(p, outer=False)
    add_solver_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="FILE.json",
                   help="also save the result (the JSON object plus the eigenmode f(x), "
                        "phi(x) and the base-state profile at threshold) to this file")
    return p


def _save_threshold(path, out, res):
    pair, prof = res.eigenpair, res.base_state.profile()
    data = dict(out, eigenmode=dict(x=pair.x.tolist(), f=pair.f.tolist(),
                                    phi=None if pair.phi is None else pair.phi.tolist(),
                                    lambda_=pair.value),
                base_state={k: v.tolist() for k, v in prof.items()},
                units="x = r/l_g, W = w/h, stresses in B/(h l_g^2), u_r in h^2/l_g; "
                      "d_w and lengths without _over_ in metres")
    with open(path, "w") as fh:
        json.dump(data, fh)


def _run_threshold(args):
    from .threshold import threshold
    problem, sheet = problem_from_args(args)
    res = threshold(problem, modes=args.modes, model=args.model, N=args.N,
                    N_base=args.N_base, backend=args.backend, check=not args.no_check)
    out = res.to_dict()
    if sheet is not None:
        out.update(d_w=res.d_w_over_h * sheet.h, h=sheet.h, l_g=sheet.l_g, mu=sheet.mu,
                   R=res.base_state.X * sheet.l_g)
        for row in out["modes"]:
            row["d_w"] = None if row["d_w_over_h"] is None else row["d_w_over_h"] * sheet.h
    if args.out:
        _save_threshold(args.out, out, res)
    if args.json:
        print(json.dumps(out))
        return
    A = "inf" if math.isinf(problem.A) else f"{problem.A:.4g}"
    print(f"wrinkling threshold, model {res.model}, backend {res.backend}, N = {res.N} "
          f"(base {res.N_base})")
    print(f"  nu = {problem.nu:g}, x0 = r_ind/l_g = {problem.x0:.4g}, a/l_g = {A}, "
          f"tau = {problem.tau:.4g}")
    print(f"  m* = {res.m}   d_w / h = {res.d_w_over_h:.6f}   R / l_g = {res.base_state.X:.5f}"
          f"   (continuous m = {res.m_continuous:.3f})")
    if sheet is not None:
        print(f"  d_w = {out['d_w'] * 1e3:.4f} mm  (h = {sheet.h * 1e3:g} mm, "
              f"l_g = {sheet.l_g * 1e3:.4g} mm, mu = {sheet.mu:g})")
    print(f"  checks: drift ratio {res.drift:.1e}, d_w change N -> 3N/2 "
          f"{res.resolution_change:.1e}, converged: {res.converged}")
    print("     m   d_w/h")
    for t in res.modes:
        mark = "  <- m*" if t.m == res.m else ""
        val = "   stable" if t.d_w_over_h is None else f"{t.d_w_over_h:9.4f}"
        print(f"  {t.m:4d} {val}{mark}")


def _parser():
    p = argparse.ArgumentParser(prog="python -m stability",
                                description="Wrinkling of a heavy elastic sheet lifted "
                                            "from a frictional plane.")
    sub = p.add_subparsers(dest="command", required=True)
    _threshold_parser(sub)
    from . import map_cli, scan_cli, validate
    scan_cli.add_scan_parser(sub)
    scan_cli.add_fit_parser(sub)
    map_cli.add_map_parser(sub)
    validate.add_parser(sub)
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "threshold":
            _run_threshold(args)
        elif args.command == "scan":
            from . import scan_cli
            return scan_cli.run_scan(args)
        elif args.command == "fit":
            from . import scan_cli
            return scan_cli.run_fit(args)
        elif args.command == "map":
            from . import map_cli
            map_cli.run_map(args)
        elif args.command == "validate":
            from . import validate
            validate.run(args)
    except SlepcMissing as exc:
        fail(str(exc))
    except (ValueError, RuntimeError, NewtonError) as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return 0
