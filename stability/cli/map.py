"""``python -m stability map``: the stability map lambda_min(d/h, m) as a figure.

    python -m stability map --d-range 8:26:19 --modes 4:11 --out map.png

computes lambda_min(d, m) on the grid of lifts (one continued base state per
d, :func:`stability.modemap.mode_curve`) and draws it with
:func:`stability.plot.stability_map`: the diverging colour map centred at 0,
the neutral curve lambda = 0 and the first unstable mode m*.  The figure
format follows the suffix of ``--out`` (.png or .pdf).
"""
from __future__ import annotations

import math
import os

import numpy as np

from basestates.arguments import add_problem_arguments, problem_from_args
from basestates.state import Unresolved
from harness.files import check_output, save
from harness.options import EXIT_WRITE, computing, range_type

from .options import add_solver_arguments, settings_from_args

__all__ = ["add_parser", "run", "FORMATS", "DPI"]

#: the accepted --dpi range (checked before the map is computed)
DPI = (10, 1200)

FORMATS = (".png", ".pdf")


def add_parser(sub):
    """Add the ``map`` subcommand to an argparse subparsers object; returns its parser."""
    p = sub.add_parser(
        "map", help="stability map lambda_min(d/h, m) as a PNG or PDF figure",
        description="Stability map: the smallest eigenvalue lambda_min(d/h, m) of each "
                    "mode m on a grid of lifts d/h, as a diverging colour map centred at "
                    "0 (stable > 0), with the neutral curve lambda = 0 and the first "
                    "unstable mode m* marked.")
    add_problem_arguments(p)
    add_solver_arguments(p, check=False, search=False)
    p.add_argument("--d-range", type=range_type("--d-range", "span"), default=(8.0, 26.0, 19),
                   metavar="START:STOP:COUNT",
                   help="grid of lifts d/h (default 8:26:19)")
    p.add_argument("--d-spacing", choices=("linear", "log"), default="linear",
                   help="spacing of the d/h grid (default linear)")
    p.add_argument("--out", required=True,
                   help="figure file; the suffix (.png or .pdf) sets the format")
    p.add_argument("--dpi", type=int, default=150,
                   help=f"resolution of a PNG, {DPI[0]} to {DPI[1]} (default 150)")
    p.add_argument("--data", metavar="NPZ",
                   help="also save deltas, modes and lam to this .npz file")
    p.add_argument("--overwrite", action="store_true",
                   help="replace existing --out / --data files")
    p.set_defaults(run=run)
    return p


def _grid(d_range, spacing):
    start, stop, count = d_range
    if spacing == "log":
        return np.geomspace(start, stop, count)
    return np.linspace(start, stop, count)


def run(args) -> int:
    """Compute and write the stability map of parsed ``map`` arguments.

    Both files are checked before anything is computed (suffix, directory,
    an existing file without --overwrite); prints a summary (m*,
    interpolated d_w/h).  An unresolved base state raises
    :class:`basestates.state.Unresolved` with the --N-base hint.
    """
    check_output(args.out, "--out", overwrite=args.overwrite, suffixes=FORMATS)
    if not DPI[0] <= args.dpi <= DPI[1]:
        raise ValueError(f"--dpi {args.dpi}: must lie in [{DPI[0]}, {DPI[1]}] (dots per inch "
                         "of a PNG; a 6 x 4 inch figure at 1200 is 7200 x 4800 pixels)")
    if args.data:
        check_output(args.data, "--data", overwrite=args.overwrite, suffixes=(".npz",))
    problem, sheet = problem_from_args(args)
    settings = settings_from_args(args)
    deltas = _grid(args.d_range, getattr(args, "d_spacing", "linear"))
    modes = settings.modes
    try:
        from ..modemap import mode_curve
        with computing():
            deltas, _, lam = mode_curve(problem, deltas, settings)
    except Unresolved as exc:
        raise Unresolved(f"{exc} (--N-base is {args.N_base}; the top of --d-range, "
                         f"d/h = {deltas[-1]:g}, needs the most)") from exc

    from .. import plot
    A = "inf" if math.isinf(problem.A) else f"{problem.A:.3g}"
    title = (f"{args.model} model, nu = {problem.nu:g}, x0 = {problem.x0:.3g}, "
             f"a/l_g = {A}, tau = {problem.tau:.3g}, {problem.outer}")
    if sheet is not None:
        title += f"\nh = {sheet.h * 1e3:g} mm, l_g = {sheet.l_g * 1e3:.3g} mm"
    fig = plot.stability_map(deltas, modes, lam, title=title)
    fig.axes[0].title.set_fontsize("small")
    fmt = os.path.splitext(args.out)[1].lower()[1:]
    ok = save(args.out, lambda p: fig.savefig(p, dpi=args.dpi, format=fmt),
                f"(the figure is lost; its data:)\ndeltas = {deltas.tolist()}\n"
                f"modes = {list(modes)}\nlambda_min = {lam.tolist()}")
    if args.data and ok:
        def write_npz(p):
            with open(p, "wb") as fh:
                np.savez(fh, deltas=deltas, modes=np.array(modes), lam=lam)
        ok = save(args.data, write_npz, f"deltas = {deltas.tolist()}\nmodes = "
                    f"{list(modes)}\nlambda_min = {lam.tolist()}", "--data")
    if not ok:
        return EXIT_WRITE
    from ..modemap import neutral_curve
    dw = neutral_curve(deltas, lam)
    if np.isfinite(dw).any():
        j = int(np.nanargmin(dw))
        print(f"stability map written to {args.out}: m* = {modes[j]}, d_w/h ~ {dw[j]:.4g} "
              f"(linear interpolation on the grid; 'threshold' gives the exact root)")
    else:
        print(f"stability map written to {args.out}: no mode crosses lambda = 0 on "
              f"d/h in [{deltas[0]:g}, {deltas[-1]:g}]")
    return 0
