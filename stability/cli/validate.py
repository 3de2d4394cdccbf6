"""``python -m stability validate``: the README's validation table, recomputed."""
from __future__ import annotations

from harness.files import check_output, save
from harness.options import EXIT_OK, EXIT_WRITE, computing


__all__ = ["add_parser", "run"]


def add_parser(sub):
    p = sub.add_parser("validate", help="recompute the README validation table",
                       description="Recompute every row of the README's validation table "
                                   "(paper value, computed values, difference) and print it; "
                                   "with --write, replace the table in that file.")
    p.add_argument("--write", metavar="README", help="replace the table in this file")
    p.add_argument("--figure", metavar="PNG", help="also write the convergence figure here")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --figure")
    p.set_defaults(run=run)
    return p


def run(args) -> int:
    from .. import validate
    if args.write:                          # every destination checked before computing
        validate.BLOCK.check(args.write)
    if args.figure:
        check_output(args.figure, "--figure", overwrite=args.overwrite, suffixes=(".png",))
    with computing():
        table = validate.render()
    if args.write and not validate.BLOCK.save(args.write, table):
        return EXIT_WRITE                   # the table was printed instead
    print(table)
    if args.figure:
        with computing():
            if not save(args.figure, validate.convergence_figure, "(the figure is lost: "
                        "write it elsewhere)", "--figure"):
                return EXIT_WRITE
    return EXIT_OK
