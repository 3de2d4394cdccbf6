"""Command line: ``python -m stability`` (installed as ``sheet-stability``).

One module per subcommand, each with ``add_parser(sub)`` and ``run(args)``:
``threshold`` (one wrinkling threshold), ``scan`` (a grid of thresholds),
``fit`` (the friction law of a scan), ``map`` (the stability map as a
figure) and ``validate`` (the README's validation table); shared options in
:mod:`stability.cli.options` (the solver options; the rest is ``harness.options``).
"""
from __future__ import annotations

import argparse
import sys

from basestates.lifted import NewtonError
from basestates.state import Unresolved
from harness.options import (EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, fail,
                             parse_args, printing_guarded)

from ..eigen import SlepcMissing
from . import fit, map, scan, threshold, validate

__all__ = ["main"]

SUBCOMMANDS = (threshold, scan, fit, map, validate)
EXIT_CODES = ("exit codes: 0 done, 1 computed but not converged (or some scan points "
              "failed, see the error column), 2 bad input (refused before computing), 3 a "
              "result file could not be written (the result is printed instead), 130 "
              "interrupted")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m stability",
                                description="Wrinkling of a heavy elastic sheet lifted "
                                            "from a frictional plane.", epilog=EXIT_CODES)
    sub = p.add_subparsers(dest="command", required=True)
    for module in SUBCOMMANDS:
        module.add_parser(sub)
    return p


@printing_guarded
def main(argv=None) -> int:
    args = parse_args(_parser(), argv)
    try:
        return args.run(args) or 0
    except SlepcMissing as exc:
        fail(str(exc))
    except (Unresolved, NewtonError, RuntimeError) as exc:   # computed, did not converge
        # (RuntimeError includes harness.options.ComputationFailed: a ValueError
        # raised while computing, after every input was accepted)
        fail(str(exc), EXIT_NOT_CONVERGED)
    except ValueError as exc:
        fail(str(exc), EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
