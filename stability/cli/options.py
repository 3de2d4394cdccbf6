"""The solver options of the ``python -m stability`` subcommands.

Their defaults and help are taken from :class:`stability.Settings`
(:func:`add_solver_arguments`, :func:`settings_from_args`); the ranges are
parsed by ``harness.options.parse_range``, the problem options are
``basestates.arguments``'.
"""
from __future__ import annotations

from harness.options import range_type

from ..settings import BACKENDS, DEFAULTS, METHODS, MODELS, Settings

__all__ = ["add_solver_arguments", "settings_from_args"]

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
