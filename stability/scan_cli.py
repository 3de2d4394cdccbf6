"""Command line of parameter scans and of the friction fit (paper Eqs. 32-35).

``add_scan_parser(sub)`` / ``run_scan(args)`` and ``add_fit_parser(sub)`` /
``run_fit(args)`` plug into the subparsers of ``python -m stability``;
(registered in :mod:`stability.cli`).

Scanned parameters take ``start:stop:count`` (count values, both ends
included), a comma list, or one number (then it is fixed).  The last scanned
option on the command line varies fastest.  Under ``mpiexec -n K`` (with
mpi4py importable and K > 1) the points are shared among the K ranks and
rank 0 writes the file.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from basestates.cli import add_problem_arguments, fail, parse_float, problem_from_args
from .eigen import SlepcMissing
from .scan import DEFAULT_CHAIN, scan
from .scantable import ScanTable, file_format

__all__ = ["add_scan_parser", "run_scan", "add_fit_parser", "run_fit", "parse_values",
           "scan_arguments", "mpi_world"]

#: option dest -> (grid key, 'problem' | 'sheet' | 'both', help with its default)
SCANNED = {
    "tau": ("tau", "problem", "relative frictional stress mu a h / l_g^2, Eq. 32 (default 0)"),
    "a_over_lg": ("A", "problem", "sheet radius a / l_g, 'inf' allowed (default inf)"),
    "x0": ("x0", "problem", "indenter radius r_ind / l_g (default 0.3)"),
    "nu": ("nu", "both", "Poisson's ratio in (-1, 0.5] (default 0.47, or the material's)"),
    "E": ("E", "sheet", "Young's modulus [Pa] (default: the material's)"),
    "rho": ("rho", "sheet", "density [kg/m^3] (default: the material's)"),
    "h": ("h", "sheet", "thickness [m] (needed for a sheet)"),
    "a": ("a", "sheet", "sheet radius [m] (needed for a sheet)"),
    "mu": ("mu", "sheet", "friction coefficient (default: the material's, else 0)"),
    "r_ind": ("r_ind", "sheet", "indenter radius [m] (default 1e-3)"),
    "g": ("g", "sheet", "gravity [m/s^2] (default 9.81)"),
}


def _flag(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def parse_values(text: str, option: str = "value") -> tuple:
    """'start:stop:count' (count values, both ends included), 'a,b,c' or one
    number ('inf' allowed in lists); raises argparse.ArgumentTypeError."""
    def bad(why="give a number, start:stop:count (count values, both ends included) "
                "or a comma list"):
        return argparse.ArgumentTypeError(f"{option} {text!r}: {why}")

    parts = text.split(":")
    if len(parts) not in (1, 3):
        raise bad()
    try:
        if len(parts) == 3:
            start, stop = parse_float(parts[0]), parse_float(parts[1])
            count = int(parts[2])
        else:
            values = tuple(parse_float(t) for t in text.split(","))
    except (ValueError, argparse.ArgumentTypeError):
        raise bad() from None
    if len(parts) == 3:
        if count < 1:
            raise bad(f"the count {count} must be >= 1")
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise bad("a range needs finite ends")
        values = tuple(float(v) for v in np.linspace(start, stop, count))
    if any(math.isnan(v) for v in values):
        raise bad("NaN is not a value")
    return values


def _values_type(flag: str):
    def convert(text: str) -> tuple:
        return parse_values(text, flag)
    convert.__name__ = "values"          # argparse names the type in some messages
    return convert


class _Ordered(argparse.Action):
    """Store the values and remember the command-line order of the options."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        order = [d for d in (getattr(namespace, "scan_order", None) or []) if d != self.dest]
        setattr(namespace, "scan_order", order + [self.dest])


def _add_scanned(p) -> None:
    """Re-declare the problem options so that they take lists / ranges."""
    defaults = {dest: p.get_default(dest) for dest in SCANNED}
    g = p.add_argument_group(
        "scanned parameters",
        "each as start:stop:count, a comma list, or one number (fixed); the last "
        "scanned option varies fastest. Dimensionless groups, or a sheet in SI "
        "(--material or --E ...) whose SI parameters are scanned instead.")
    for dest, (key, kind, text) in SCANNED.items():
        where = {"problem": "dimensionless", "sheet": "SI", "both": "either"}[kind]
        g.add_argument(_flag(dest), dest=dest, action=_Ordered, type=_values_type(_flag(dest)),
                       default=defaults[dest], metavar="VALUES", help=f"[{where}] {text}")
    p.set_defaults(scan_order=None)


def add_scan_parser(sub) -> argparse.ArgumentParser:
    """The ``scan`` subcommand."""
    p = sub.add_parser(
        "scan", help="wrinkling thresholds over a grid of parameters (CSV / HDF5)",
        conflict_handler="resolve", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Wrinkling threshold m*, d_w/h and d_w(m)/h at every point of a "
                    "cartesian grid of parameters, continued along the fastest one.",
        epilog="examples:\n"
               "  python -m stability scan --tau 0:2:9 --a-over-lg 33.5 --nu 0.47 "
               "--x0 0.32 --out tau.csv\n"
               "  python -m stability scan --material mold_star_15 --h 2.7e-4 --a 0.104 "
               "--mu 0:1:5 --out mu.h5\n"
               "  OPENBLAS_NUM_THREADS=1 mpiexec -n 2 python -m stability scan --tau 0:2:5 "
               "--out tau.csv\n"
               "An interrupted scan (Ctrl-C) leaves a valid partial file; --resume "
               "continues it.\nResults do not depend on interruptions or the number of "
               "ranks (except the seconds column)\nif every run uses the same BLAS "
               "thread count (OPENBLAS_NUM_THREADS=1 recommended under MPI).")
    from .cli import add_solver_arguments   # late: stability.cli may import this module
    add_problem_arguments(p, outer=False)
    add_solver_arguments(p)               # --model --backend --N --N-base --modes (parse_modes)
    _add_scanned(p)
    o = p.add_argument_group("output")
    o.add_argument("--out", metavar="FILE", help="write the table to FILE (*.csv or *.h5), "
                                                "row by row")
    o.add_argument("--resume", action="store_true",
                   help="continue FILE: points already in it are not recomputed")
    o.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    o.add_argument("--chain", type=int, default=DEFAULT_CHAIN,
                   help="longest continuation run along the fastest parameter; runs "
                        f"are shared among MPI ranks (default {DEFAULT_CHAIN}, 1 = none)")
    o.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    o.add_argument("--json", action="store_true",
                   help="print the table as JSON (metadata and rows)")
    return p


def add_fit_parser(sub) -> argparse.ArgumentParser:
    """The ``fit`` subcommand."""
    p = sub.add_parser(
        "fit", help="fit m = m0 (1 + c tau) and d_w/h = (d_w0/h)(1 + c tau)^2 to a scan",
        description="Fit the friction law of the paper (Eqs. 34-35) to a tau scan: "
                    "(a) m0, d_w0 fixed to the frictionless threshold, c free (the "
                    "paper's way); (b) all free. Integer m and the continuous m side by "
                    "side; and d_w/h = k m^2 (Eq. 33).")
    p.add_argument("file", metavar="FILE", help="a scan table (*.csv or *.h5)")
    p.add_argument("--tau-max", type=parse_float, default=2.0,
                   help="fit the points with tau < TAU_MAX (default 2, as the paper)")
    p.add_argument("--m0", type=parse_float, default=None,
                   help="frictionless m0 (default: the tau = 0 row)")
    p.add_argument("--d-w0", type=parse_float, default=None, metavar="D_W0_OVER_H",
                   help="frictionless d_w0 / h (default: the tau = 0 row)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (c, c_low, c_high, m0, d_w0_over_h, "
                        "method, fits)")
    return p


# ------------------------------------------------------------------ scan ----

def _as_values(v):
    if v is None or isinstance(v, tuple):
        return v
    return (float(v),)


def _split(args):
    """(namespace with fixed scalars, grid dict in command-line order)."""
    ns = argparse.Namespace(**vars(args))
    grid = {}
    order = list(getattr(args, "scan_order", None) or [])
    for dest in list(SCANNED):
        vals = _as_values(getattr(args, dest))
        setattr(ns, dest, None if vals is None else vals[0])
        if vals is not None and len(vals) > 1 and dest not in order:
            order.append(dest)
    for dest in order:
        vals = _as_values(getattr(args, dest))
        if vals is not None and len(vals) > 1:
            grid[dest] = vals
    return ns, grid


def scan_arguments(args) -> dict:
    """The keyword arguments of :func:`stability.scan.scan` for ``args``."""
    ns, grid = _split(args)
    problem, sheet = problem_from_args(ns)
    kind = "problem" if sheet is None else "sheet"
    for dest in grid:
        allowed = SCANNED[dest][1]
        if allowed not in (kind, "both"):
            if kind == "sheet":
                raise ValueError(f"{_flag(dest)} cannot be scanned for a sheet in SI "
                                 "(tau, a/l_g and x0 follow from it): scan --mu, --a, "
                                 "--h, --E ... instead")
            raise ValueError(f"{_flag(dest)} is an SI sheet parameter: it needs a sheet "
                             "(--material or --E with --rho, --nu, --h, --a); scan --tau, "
                             "--a-over-lg, --nu or --x0 for the dimensionless problem")
    if args.resume and not args.out:
        raise ValueError("--resume needs --out FILE (the scan to continue)")
    if args.out:
        file_format(args.out)
    return dict(base=problem, grid={SCANNED[d][0]: v for d, v in grid.items()},
                sheet=sheet, model=args.model, backend=args.backend, N=args.N,
                N_base=args.N_base, modes=args.modes, check=not args.no_check,
                chain=args.chain, out=args.out, resume=args.resume,
                overwrite=args.overwrite, progress=not args.no_progress)


def mpi_world():
    """MPI.COMM_WORLD when mpi4py is importable and the world has > 1 rank."""
    try:
        from mpi4py import MPI
    except Exception:                    # noqa: BLE001  no (working) MPI: serial
        return None
    comm = MPI.COMM_WORLD
    return comm if comm.Get_size() > 1 else None


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _print_table(table: ScanTable, out) -> None:
    keys = list(table.keys) or ["tau"]
    head = "".join(f"{k:>11}" for k in keys)
    si = "d_w" in table.columns
    print(f"{head}    m     d_w/h{'  d_w [mm]' if si else ''}   m_cont  conv  cont", file=out)
    for r in table.records():
        par = "".join(f"{r[k]:11.5g}" for k in keys)
        if r["error"]:
            print(f"{par}  failed: {r['error']}", file=out)
            continue
        mm = f" {r['d_w'] * 1e3:9.4f}" if si else ""
        print(f"{par} {r['m']:4d} {r['d_w_over_h']:9.4f}{mm} {r['m_continuous']:8.3f} "
              f"{'yes' if r['converged'] else 'NO':>5} {'yes' if r['continued'] else '-':>5}",
              file=out)


def run_scan(args) -> int:
    """Run ``scan`` for parsed arguments; returns the exit status.

    Under MPI every rank runs this; only rank 0 prints (errors included)."""
    comm = mpi_world()
    root = comm is None or comm.Get_rank() == 0

    def error(message: str):
        if root:
            fail(message)
        raise SystemExit(2)

    try:
        table = scan(comm=comm, **scan_arguments(args))
    except (ValueError, FileExistsError, SlepcMissing, ImportError) as exc:
        error(str(exc))
    except KeyboardInterrupt:
        if root:
            where = f"; partial results in {args.out}, continue with --resume" \
                if args.out else ""
            print(f"interrupted{where}", file=sys.stderr)
        return 130
    if not root:
        return 0
    failed = sum(1 for r in table.records() if r["error"])
    if args.json:
        print(json.dumps(dict(meta=table.meta(), rows=[
            {k: _json_value(v) for k, v in r.items()} for r in table.records()])))
    else:
        _print_table(table, sys.stdout)
        if args.out:
            print(f"{len(table)} points written to {args.out}"
                  + (f" ({comm.Get_size()} MPI ranks)" if comm is not None else ""))
    if failed:
        print(f"warning: {failed} of {len(table)} points failed (column error)",
              file=sys.stderr)
    return 0


# ------------------------------------------------------------------- fit ----

def run_fit(args) -> int:
    """Run ``fit`` for parsed arguments; returns the exit status."""
    from .fit import fit
    try:
        table = ScanTable.read(args.file)
        res = fit(table, m0=args.m0, d_w0=args.d_w0, tau_max=args.tau_max)
    except FileNotFoundError:
        fail(f"{args.file}: no such file")
    except (ValueError, KeyError, ImportError, OSError) as exc:
        fail(f"{args.file}: {exc}" if not isinstance(exc, ValueError) else str(exc))
    if args.json:
        print(json.dumps(res.to_dict()))
    else:
        print(res.report())
    return 0
