"""Options shared by the ``python -m stability`` subcommands.

One parser for every ``a:b[:n]`` option (:func:`parse_range`), the solver
options with their defaults and help taken from :class:`stability.Settings`
(:func:`add_solver_arguments`, :func:`settings_from_args`), and the problem
options of :mod:`basestates.cli` (the dimensionless groups or an SI sheet).
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from basestates.cli import add_problem_arguments, fail, parse_float, problem_from_args
from ..settings import BACKENDS, DEFAULTS, METHODS, MODELS, Settings

__all__ = ["parse_range", "range_type", "add_solver_arguments", "settings_from_args",
           "add_problem_arguments", "problem_from_args", "fail", "parse_float"]

_HOW = {
    "values": "give a number, start:stop:count (count >= 2 values, both ends included) "
              "or a comma list",
    "modes": "give first:last (inclusive) or a comma list of integers",
    "span": "give start:stop:count, e.g. 8:26:19 (from 8 to 26, 19 points)",
}


def parse_range(text: str, option: str, kind: str = "values"):
    """Parse the ``a:b[:n]`` syntax of every range option.

    kind 'values' : 'start:stop:count' (count >= 2, both ends included), a
        comma list or one number ('inf' allowed) -> tuple of floats
    kind 'modes'  : 'first:last' (inclusive) or a comma list -> tuple of ints
    kind 'span'   : 'start:stop:count' with 0 < start < stop -> (start, stop, count)

    Raises argparse.ArgumentTypeError naming the option.
    """
    def bad(why=None):
        return argparse.ArgumentTypeError(f"{option} {text!r}: {why or _HOW[kind]}")

    parts = text.split(":")
    try:
        if kind == "modes":
            if len(parts) == 2:
                a, b = int(parts[0]), int(parts[1])
                if b < a:
                    raise bad(f"the last mode {b} is below the first {a}")
                return tuple(range(a, b + 1))
            if len(parts) != 1:
                raise bad()
            return tuple(int(t) for t in text.split(","))
        if len(parts) == 3:
            start, stop, count = parse_float(parts[0]), parse_float(parts[1]), int(parts[2])
        elif len(parts) == 1 and kind == "values":
            values = tuple(parse_float(t) for t in text.split(","))
            if any(math.isnan(v) for v in values):
                raise bad("NaN is not a value")
            return values
        else:
            raise bad()
    except ValueError:
        raise bad() from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise bad("a range needs finite ends")
    if count < 2:
        raise bad(f"the count {count} must be >= 2 (give one number for a single value)")
    if kind == "span":
        if not 0 < start < stop:
            raise bad("need 0 < start < stop")
        return start, stop, count
    return tuple(float(v) for v in np.linspace(start, stop, count))


def range_type(option: str, kind: str = "values"):
    """An argparse ``type=`` for :func:`parse_range`."""
    def convert(text: str):
        return parse_range(text, option, kind)
    convert.__name__ = kind             # argparse names the type in some messages
    return convert


def _span_text(modes) -> str:
    return f"{modes[0]}:{modes[-1]}" if tuple(modes) == tuple(range(modes[0], modes[-1] + 1)) \
        else ",".join(map(str, modes))


def add_solver_arguments(p, check: bool = True, search: bool = True) -> None:
    """--model --backend --N --N-base --modes, and for a threshold search (``search``)
    --method --table --d-max [--no-check]; defaults from Settings."""
    d = DEFAULTS
    g = p.add_argument_group("solver")
    g.add_argument("--model", choices=MODELS, default=d.model,
                   help=f"'coupled' (full linearisation) or 'paper' (Eq. 29) "
                        f"(default {d.model})")
    g.add_argument("--backend", choices=BACKENDS, default=d.backend,
                   help=f"eigen solver: dense QZ, sparse ARPACK, slepc (default {d.backend})")
    g.add_argument("--N", type=int, default=d.N,
                   help=f"Chebyshev points of the mode (default {d.N})")
    g.add_argument("--N-base", type=int, default=d.N_base,
                   help=f"Chebyshev points of the base state (default {d.N_base})")
    if search:
        g.add_argument("--method", choices=METHODS, default=d.method,
                       help=f"'newton' (Newton on the neutral curve, m real) or 'sweep' "
                            f"(every mode bracketed and rooted) (default {d.method})")
    g.add_argument("--modes", type=range_type("--modes", "modes"), default=None,
                   help=f"azimuthal wavenumbers searched, 'first:last' or a list; giving "
                        f"it also prints the per-mode table "
                        f"(default {_span_text(d.modes)})")
    if not search:
        return
    g.add_argument("--table", action="store_true",
                   help="compute and print d_w(m) for every searched mode (method newton "
                        "otherwise computes the integers around m_c only)")
    g.add_argument("--d-max", type=float, default=d.delta_max,
                   help=f"the bound in d/h below which a mode must go unstable "
                        f"(default {d.delta_max:g})")
    if check:
        g.add_argument("--no-check", action="store_true",
                       help="skip the 3N/2 resolution check of the threshold (the result "
                            "then says 'not checked')")


def settings_from_args(args) -> Settings:
    """The Settings of parsed solver options (validated: ValueError names the field)."""
    modes = DEFAULTS.modes if args.modes is None else args.modes
    extra = {}
    if hasattr(args, "method"):
        extra = dict(method=args.method, delta_max=args.d_max, table=bool(args.table))
    return Settings(model=args.model, backend=args.backend, N=args.N, N_base=args.N_base,
                    modes=modes, check=not getattr(args, "no_check", False), **extra)
