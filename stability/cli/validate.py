"""``python -m stability validate``: the README's validation table, recomputed."""
from __future__ import annotations


__all__ = ["add_parser", "run"]


def add_parser(sub):
    p = sub.add_parser("validate", help="recompute the README validation table",
                       description="Recompute every row of the README's validation table "
                                   "(paper value, computed values, difference) and print it; "
                                   "with --write, replace the table in that file.")
    p.add_argument("--write", metavar="README", help="replace the table in this file")
    p.add_argument("--figure", metavar="PNG", help="also write the convergence figure here")
    p.set_defaults(run=run)
    return p


def run(args) -> int:
    from .. import validate
    if args.figure:
        validate.convergence_figure(args.figure)
    table = validate.render()
    if args.write:
        validate.BLOCK.write(args.write, table)
    print(table)
    return 0
