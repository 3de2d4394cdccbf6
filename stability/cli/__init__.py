"""Command line: ``python -m stability`` (installed as ``sheet-stability``).

One module per subcommand, each with ``add_parser(sub)`` and ``run(args)``:
``threshold`` (one wrinkling threshold), ``scan`` (a grid of thresholds),
``fit`` (the friction law of a scan), ``map`` (the stability map as a
figure) and ``validate`` (the README's validation table); shared options in
:mod:`stability.cli.options`.
"""
from __future__ import annotations

import argparse
import sys

from basestates.lifted import NewtonError
from ..eigen import SlepcMissing
from . import fit, map, scan, threshold, validate
from .options import fail

__all__ = ["main"]

SUBCOMMANDS = (threshold, scan, fit, map, validate)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m stability",
                                description="Wrinkling of a heavy elastic sheet lifted "
                                            "from a frictional plane.")
    sub = p.add_subparsers(dest="command", required=True)
    for module in SUBCOMMANDS:
        module.add_parser(sub)
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.run(args) or 0
    except SlepcMissing as exc:
        fail(str(exc))
    except (ValueError, RuntimeError, NewtonError) as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
