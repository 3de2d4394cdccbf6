"""The ``map`` subcommand: the stability map lambda_min(d/h, m) as a figure.

    python -m stability map --d-range 8:26:19 --modes 4:11 --out map.png

computes lambda_min(d, m) on the grid of lifts (one continued base state per
d, :func:`stability.threshold.mode_curve`) and draws it with
:func:`stability.plot.stability_map`: the diverging colour map centred at 0,
the neutral curve lambda = 0 and the first unstable mode m*.  The figure
format follows the suffix of ``--out`` (.png or .pdf).

Register it in the ``stability`` command line with::

    from .map_cli import add_map_parser, run_map
    add_map_parser(sub)                     # in _parser()
    ...
    elif args.command == "map":
        run_map(args)
"""
from __future__ import annotations

import argparse
import math
import os

import numpy as np

from basestates.cli import add_problem_arguments, problem_from_args

__all__ = ["add_map_parser", "run_map", "parse_range", "FORMATS"]

FORMATS = (".png", ".pdf")


def parse_range(text: str) -> tuple[float, float, int]:
    """'start:stop:count' -> (start, stop, count), 0 < start < stop, count >= 2."""
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--d-range {text!r}: give start:stop:count, e.g. 8:26:19 (d/h from 8 to 26, "
            "19 points)")
    if not (math.isfinite(start) and math.isfinite(stop) and 0 < start < stop):
        raise argparse.ArgumentTypeError(
            f"--d-range {text!r}: need 0 < start < stop (lifts d/h are positive)")
    if count < 2:
        raise argparse.ArgumentTypeError(f"--d-range {text!r}: count must be >= 2")
    return start, stop, count


def add_map_parser(sub):
    """Add the ``map`` subcommand to an argparse subparsers object; returns its parser."""
    from .cli import add_solver_arguments          # lazy: cli.py may import this module

    p = sub.add_parser(
        "map", help="stability map lambda_min(d/h, m) as a PNG or PDF figure",
        description="Stability map: the smallest eigenvalue lambda_min(d/h, m) of each "
                    "mode m on a grid of lifts d/h, as a diverging colour map centred at "
                    "0 (stable > 0), with the neutral curve lambda = 0 and the first "
                    "unstable mode m* marked.")
    add_problem_arguments(p)
    add_solver_arguments(p)
    p.add_argument("--d-range", type=parse_range, default=(8.0, 26.0, 19),
                   metavar="START:STOP:COUNT",
                   help="grid of lifts d/h (default 8:26:19)")
    p.add_argument("--d-spacing", choices=("linear", "log"), default="linear",
                   help="spacing of the d/h grid (default linear)")
    p.add_argument("--out", required=True,
                   help="figure file; the suffix (.png or .pdf) sets the format")
    p.add_argument("--dpi", type=int, default=150, help="resolution of a PNG (default 150)")
    p.add_argument("--data", metavar="NPZ",
                   help="also save deltas, modes and lam to this .npz file")
    p.set_defaults(run=run_map)
    return p


def _grid(d_range, spacing):
    start, stop, count = d_range
    if spacing == "log":
        return np.geomspace(start, stop, count)
    return np.linspace(start, stop, count)


def run_map(args) -> dict:
    """Compute and write the stability map of parsed ``map`` arguments.

    Returns a summary dict (out path, m*, interpolated d_w/h, per-mode d_w/h).
    Raises ValueError for a bad output suffix or an unconverged base state.
    """
    suffix = os.path.splitext(args.out)[1].lower()
    if suffix not in FORMATS:
        raise ValueError(f"--out {args.out!r}: the suffix must be one of {FORMATS} "
                         "(it sets the figure format)")
    problem, sheet = problem_from_args(args)
    deltas = _grid(args.d_range, getattr(args, "d_spacing", "linear"))
    modes = tuple(args.modes)

    from .threshold import mode_curve
    try:
        deltas, _, lam = mode_curve(problem, modes=modes, deltas=deltas, model=args.model,
                                    N=args.N, N_base=args.N_base, backend=args.backend)
    except ValueError as exc:
        if "did not converge" in str(exc):
            raise ValueError(f"{exc} (--N-base is {args.N_base}; the top of --d-range, "
                             f"d/h = {deltas[-1]:g}, needs the most)") from exc
        raise

    from . import plot
    A = "inf" if math.isinf(problem.A) else f"{problem.A:.3g}"
    title = (f"{args.model} model, nu = {problem.nu:g}, x0 = {problem.x0:.3g}, "
             f"a/l_g = {A}, tau = {problem.tau:.3g}, {problem.outer}")
    if sheet is not None:
        title += f"\nh = {sheet.h * 1e3:g} mm, l_g = {sheet.l_g * 1e3:.3g} mm"
    fig = plot.stability_map(deltas, modes, lam, title=title)
    fig.axes[0].title.set_fontsize("small")
    directory = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(directory, exist_ok=True)
    fig.savefig(args.out, dpi=args.dpi)
    if getattr(args, "data", None):
        np.savez(args.data, deltas=deltas, modes=np.array(modes), lam=lam)
    dw = plot.neutral_curve(deltas, lam)
    summary = dict(out=args.out, modes=list(modes),
                   d_w_over_h=[None if not np.isfinite(v) else float(v) for v in dw])
    if np.isfinite(dw).any():
        j = int(np.nanargmin(dw))
        summary.update(m=int(modes[j]), d_w_over_h_star=float(dw[j]))
        print(f"stability map written to {args.out}: m* = {modes[j]}, d_w/h ~ {dw[j]:.4g} "
              f"(linear interpolation on the grid; 'threshold' gives the exact root)")
    else:
        summary.update(m=None, d_w_over_h_star=None)
        print(f"stability map written to {args.out}: no mode crosses lambda = 0 on "
              f"d/h in [{deltas[0]:g}, {deltas[-1]:g}]")
    return summary
