"""``python -m stability scan``: thresholds over a grid of parameters.

Scanned parameters take ``start:stop:count`` (count >= 2 values, both ends
included), a comma list, or one number (then it is fixed).  The last scanned
option on the command line varies fastest.  Under ``mpiexec -n K`` (with
mpi4py importable and K > 1) the points are shared among the K ranks and
rank 0 writes the file.
"""
from __future__ import annotations

import argparse
import json
import sys

from basestates import Problem
from basestates.arguments import add_problem_arguments, problem_from_args
from harness.jsonable import jsonable
from harness.options import (EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK,
                             EXIT_WRITE, fail, range_type)

from ..eigen import SlepcMissing
from ..scans import DEFAULT_CHAIN, ScanTable, file_format, scan
from .options import add_solver_arguments, settings_from_args

__all__ = ["add_parser", "run", "scan_arguments", "mpi_world"]

#: option dest -> (grid key, 'problem' | 'sheet' | 'both', help with its default)
_D = Problem()
SCANNED = {
    "tau": ("tau", "problem", f"relative frictional stress mu a h / l_g^2, Eq. 32 "
                              f"(default {_D.tau:g})"),
    "a_over_lg": ("A", "problem", f"sheet radius a / l_g, 'inf' allowed (default {_D.A})"),
    "x0": ("x0", "problem", f"indenter radius r_ind / l_g (default {_D.x0})"),
    "nu": ("nu", "both", f"Poisson's ratio in (-1, 0.5] (default {_D.nu}, or the "
                         "material's)"),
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
        g.add_argument(_flag(dest), dest=dest, action=_Ordered, type=range_type(_flag(dest)),
                       default=defaults[dest], metavar="VALUES", help=f"[{where}] {text}")
    p.set_defaults(scan_order=None)


def add_parser(sub) -> argparse.ArgumentParser:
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
               "thread count (OPENBLAS_NUM_THREADS=1 recommended under MPI).\n"
               "Limits: at most 10000 values in one range option, 100000 points in one "
               "scan.")
    add_problem_arguments(p, outer=False)
    add_solver_arguments(p)
    _add_scanned(p)
    o = p.add_argument_group("output")
    o.add_argument("--out", metavar="FILE", help="write the table to FILE (*.csv or *.h5), "
                                                "row by row")
    o.add_argument("--resume", action="store_true",
                   help="continue FILE: points already in it are not recomputed")
    o.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    o.add_argument("--retry-failed", action="store_true",
                   help="with --resume: compute the failed points of FILE again")
    o.add_argument("--chain", type=int, default=DEFAULT_CHAIN,
                   help="longest continuation run along the fastest parameter; runs "
                        f"are shared among MPI ranks (default {DEFAULT_CHAIN}, 1 = none)")
    o.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    o.add_argument("--json", action="store_true",
                   help="print the table as JSON (metadata and rows)")
    p.set_defaults(run=run)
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
    if args.resume and args.overwrite:
        raise ValueError("--resume continues FILE, --overwrite replaces it: give one")
    if args.out:
        file_format(args.out)
    return dict(base=problem, grid={SCANNED[d][0]: v for d, v in grid.items()},
                sheet=sheet, settings=settings_from_args(args), chain=args.chain,
                out=args.out, resume=args.resume, overwrite=args.overwrite,
                retry_failed=args.retry_failed, progress=not args.no_progress)


def mpi_world():
    """MPI.COMM_WORLD when mpi4py is importable and the world has > 1 rank."""
    try:
        from mpi4py import MPI
    except Exception:                    # noqa: BLE001  no (working) MPI: serial
        return None
    comm = MPI.COMM_WORLD
    return comm if comm.Get_size() > 1 else None


def _on_disk(path, table) -> bool:
    """The file ``path`` holds ``table`` (every row, read back)."""
    try:
        return ScanTable.read(path).same_as(table)
    except (ValueError, OSError):
        return False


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
        conv = {True: "yes", False: "NO", None: "-"}[r["converged"]]
        print(f"{par} {r['m']:4d} {r['d_w_over_h']:9.4f}{mm} {r['m_continuous']:8.3f} "
              f"{conv:>5} {'yes' if r['continued'] else '-':>5}", file=out)


def run(args) -> int:
    """Run ``scan`` for parsed arguments; returns the exit status.

    Under MPI every rank runs this; only rank 0 prints (errors included)."""
    comm = mpi_world()
    root = comm is None or comm.Get_rank() == 0

    def error(message: str):
        if root:
            fail(message)
        raise SystemExit(EXIT_BAD_INPUT)

    try:
        table = scan(comm=comm, **scan_arguments(args))
    except (ValueError, FileExistsError, SlepcMissing, ImportError) as exc:
        error(str(exc))
    except KeyboardInterrupt:
        if root:
            where = f"; partial results in {args.out}, continue with --resume" \
                if args.out else ""
            print(f"interrupted{where}", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not root:
        return EXIT_OK
    if args.out and not _on_disk(args.out, table):
        print(f"error: --out {args.out!r} does not hold the scan (a write failed while "
              "computing); the table follows on stdout", file=sys.stderr)
        sys.stdout.write(json.dumps(dict(meta=table.meta(), rows=jsonable(table.records())))
                         + "\n" if args.json else
                         table.csv_header() + "".join(table.csv_line(r) for r in table.rows))
        return EXIT_WRITE
    failed = sum(1 for r in table.records() if r["error"])
    if args.json:
        print(json.dumps(dict(meta=table.meta(), rows=jsonable(table.records()))))
    else:
        _print_table(table, sys.stdout)
        if args.out:
            print(f"{len(table)} points written to {args.out}"
                  + (f" ({comm.Get_size()} MPI ranks)" if comm is not None else ""))
    computed = [r for r in table.records() if not r["error"]]
    edge = sum(1 for r in computed if r["edge"])
    unresolved = sum(1 for r in computed if not r["edge"] and r["converged"] is False)
    if failed or edge or unresolved:
        what = [f"{failed} failed (see the column error)"] if failed else []
        what += [f"{edge} have m* at an end of the searched modes (widen --modes)"] \
            if edge else []
        what += [f"{unresolved} did not pass the resolution check (raise --N and --N-base)"] \
            if unresolved else []
        hint = (f"; continue with --resume --retry-failed --out {args.out} to compute the "
                "failed points again" if failed and args.out else "")
        print(f"error: of {len(table)} points, {' and '.join(what)}{hint}", file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK
