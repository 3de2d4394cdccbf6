"""Benchmark: method='newton' against method='sweep' in the same run, checks on (issue 9).

    .venv/bin/python benchmarks/bench_threshold_methods.py [--quick] [--repeat N]

find_threshold(problem, modes=range(3, 15), method=...) with the default check
(drift ratio and the N -> 3N/2 change at m*) for the frictionless problem
(nu = 0.47, x0 = 0.3, a/l_g = inf) and the Fig. 2 sheet (mold_star_15,
h = 0.27 mm, a = 104 mm, r_ind = 1 mm, mu = 0.32).  Targets: newton <= 0.12 s
and >= 5x faster than the sweep, the ratio taken in the same run.
Writes benchmarks/results/bench_threshold_methods.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

import basestates as bs
from stability import find_threshold

NAME = "bench_threshold_methods"


def measure(args):
    rep = args.repeat or (3 if args.quick else 10)
    sheet = bs.Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=0.32)
    cases = {"frictionless, a/l_g = inf, nu = 0.47, x0 = 0.3": TH.PROBLEM,
             "Fig. 2 sheet, mu = 0.32": sheet.problem()}
    out = {}
    for name, prob in cases.items():
        row = {}
        for meth in TH.METHODS:
            r = find_threshold(prob, modes=TH.MODES, method=meth)
            t = C.timeit(lambda: find_threshold(prob, modes=TH.MODES, method=meth),
                         repeat=rep if meth == "newton" else max(2, rep // 3), warmup=0)
            row[meth] = dict(time=t, m=r.m, d_w=r.d_w_over_h, m_c=r.m_continuous,
                             converged=r.converged)
        row["ratio"] = row["sweep"]["time"]["median"] / row["newton"]["time"]["median"]
        row["rel_diff_d_w"] = abs(row["newton"]["d_w"] / row["sweep"]["d_w"] - 1)
        row["verdict_time"] = C.verdict(row["newton"]["time"]["median"], TH.TARGETS["newton_s"])
        row["verdict_ratio"] = C.verdict(row["ratio"], TH.TARGETS["newton_ratio"], "min")
        out[name] = row
    return {"g_newton": dict(modes=list(TH.MODES), cases=out, target_s=TH.TARGETS["newton_s"],
                             target_ratio=TH.TARGETS["newton_ratio"])}


def report(out):
    g = out["g_newton"]
    print(f"\n(g) find_threshold(m = 3..14, check=True): method newton against sweep, same run "
          f"(targets <= {g['target_s']:g} s and >= {g['target_ratio']:g}x)")
    rows = []
    for name, r in g["cases"].items():
        n, w = r["newton"], r["sweep"]
        rows.append((name, C.ms(n["time"]["median"]), C.ms(w["time"]["median"]),
                     f"{r['ratio']:.1f}x", f"m* {n['m']}/{w['m']}",
                     f"{r['rel_diff_d_w']:.1e}", f"m_c {n['m_c']:.4f}",
                     f"{r['verdict_time']}, {r['verdict_ratio']}"))
    print(C.table(rows, ["case", "newton", "sweep", "ratio", "m* n/s", "d_w diff",
                         "m_c", "time, ratio"]))


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report))
