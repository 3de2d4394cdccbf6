"""``python -m stability fit``: the friction law of the paper fitted to a scan (Eqs. 33-35)."""
from __future__ import annotations

import argparse
import json

from harness.jsonable import jsonable
from harness.options import fail, parse_float


__all__ = ["add_parser", "run"]


def add_parser(sub) -> argparse.ArgumentParser:
    """The ``fit`` subcommand."""
    p = sub.add_parser(
        "fit", help="fit m = m0 (1 + c tau) and d_w/h = (d_w0/h)(1 + c tau)^2 to a scan",
        description="Fit the friction law of the paper (Eqs. 34-35) to a tau scan: "
                    "(a) m0, d_w0 fixed to the frictionless threshold, c free (the "
                    "paper's way); (b) all free. Integer m and the continuous m side by "
                    "side; and d_w/h = k m^2 (Eq. 33).")
    p.add_argument("file", metavar="FILE", help="a scan table (*.csv or *.h5)")
    p.add_argument("--tau-max", type=parse_float, default=2.0,
                   help="fit the points with tau < TAU_MAX (default 2, as the paper)")
    p.add_argument("--m0", type=parse_float, default=None,
                   help="frictionless m0 (default: the tau = 0 row)")
    p.add_argument("--d-w0", type=parse_float, default=None, metavar="D_W0_OVER_H",
                   help="frictionless d_w0 / h (default: the tau = 0 row)")
    p.add_argument("--where", metavar="KEY=VALUE", action="append", default=[],
                   help="fit the rows with KEY = VALUE only (a table that scans more than "
                        "tau; repeat for several keys), e.g. --where A=33.5")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (c, c_low, c_high, m0, d_w0_over_h, "
                        "method, fits)")
    p.set_defaults(run=run)
    return p


def run(args) -> int:
    """Run ``fit`` for parsed arguments; returns the exit status."""
    try:
        where = {}
        for item in args.where:
            key, sep, value = item.partition("=")
            if not sep:
                raise ValueError(f"--where {item!r}: give KEY=VALUE, e.g. A=33.5")
            key = key.strip()
            if key in where:
                raise ValueError(f"--where {key} given twice ({key}={where[key]:g} and "
                                 f"{item}): a row has one value of each key; fit one "
                                 "selection at a time")
            where[key] = parse_float(value)
        from ..fit import fit                  # on use: scipy.stats is slow to import
        from ..scans import ScanTable
        table = ScanTable.read(args.file, strict=True)
        res = fit(table, m0=args.m0, d_w0=args.d_w0, tau_max=args.tau_max, where=where)
    except FileNotFoundError:
        fail(f"{args.file}: no such file")
    except argparse.ArgumentTypeError as exc:
        fail(f"--where: {exc}")
    except (ValueError, KeyError, ImportError, OSError) as exc:
        text = str(exc)
        fail(text if text.startswith(str(args.file)) else f"{args.file}: {text}")
    if args.json:
        print(json.dumps(jsonable(res.to_dict())))
    else:
        print(res.report())
    return 0
