"""``python -m stability validate``: the README's validation table, recomputed."""
from __future__ import annotations

def add_parser(sub):
    p = sub.add_parser("validate", help="recompute the README validation table")
    p.add_argument("--write", metavar="README", help="replace the table in this file")
    return p


def run(args):
    raise NotImplementedError
