"""Benchmark: the frictionless threshold over m = 3..14 (stability.find_threshold).

    .venv/bin/python benchmarks/bench_threshold_search.py [--quick] [--method newton|sweep]

find_threshold(problem, modes=range(3, 15), check=False) and check=True, plus
check=False with backend='sparse' and 'slepc' (skipped without SLEPc), a cProfile
of the check=False run and the call counts of its stages.  ``--method`` (default
'newton', the toolkit's default since issue 9; the README's 0.92 s / 1.04 s were
measured with the sweep, before that).  Target < 0.5 s.
Writes benchmarks/results/bench_threshold_search.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

from stability import eigen, find_threshold

NAME = "bench_threshold_search"


def measure(args):
    rep = args.repeat or (2 if args.quick else 5)
    meth = args.method

    def thr(**kw):
        return find_threshold(TH.PROBLEM, modes=TH.MODES, method=meth, **kw)
    r0 = thr(check=False)
    t0 = C.timeit(lambda: thr(check=False), repeat=rep, warmup=0)
    r1 = thr(check=True)
    t1 = C.timeit(lambda: thr(check=True), repeat=rep, warmup=0)
    backends = {}
    for be in ("sparse", "slepc"):
        if be == "slepc" and not eigen.slepc_available():
            backends[be] = "skipped: SLEPc not installed"
            continue
        rb = thr(check=False, backend=be)
        tb = C.timeit(lambda: thr(check=False, backend=be), repeat=rep, warmup=0)
        backends[be] = dict(time=tb, m=rb.m, d_w=rb.d_w_over_h,
                            rel_diff_vs_dense=abs(rb.d_w_over_h - r0.d_w_over_h) / r0.d_w_over_h)
    total, rows = C.profile_rows(lambda: thr(check=False))
    ncalls = {k: sum(r["ncalls"] for r in rows if r["function"].endswith(k))
              for k in ("(newton)", "(assemble)", "(_dense)")}
    target = TH.TARGETS["threshold_s"]
    return {"c_threshold": dict(
        method=meth, modes=list(TH.MODES), result=r1.to_dict(), m=r0.m, d_w=r0.d_w_over_h,
        modes_d_w={t.m: t.d_w_over_h for t in r0.modes},
        time_check_false=t0, time_check_true=t1, check_false_other_backends=backends,
        profile=C.top(total, rows), profile_cumulative=C.top(total, rows, key="cumtime"),
        parts=TH.profile_parts(rows), calls=ncalls, target_s=target,
        verdict_check_false=C.verdict(t0["median"], target),
        verdict_check_true=C.verdict(t1["median"], target))}


def report(out):
    c = out["c_threshold"]
    res = c["result"]
    drift = "-" if res["drift"] is None else f"{res['drift']:.1e}"
    change = "-" if res["resolution_change"] is None else f"{res['resolution_change']:.1e}"
    print(f"\n(c) threshold over m = 3..14, method {c['method']!r}: m* = {c['m']}, d_w/h = "
          f"{c['d_w']:.10g}, drift {drift}, resolution change {change}")
    tgt = f"< {c['target_s']:g} s"
    rows = [("check=False", C.ms(c["time_check_false"]["median"]), tgt, c["verdict_check_false"]),
            ("check=True", C.ms(c["time_check_true"]["median"]), tgt, c["verdict_check_true"])]
    for be, v in c["check_false_other_backends"].items():
        if isinstance(v, dict):
            rows.append((f"check=False, backend={be}", C.ms(v["time"]["median"]), "",
                         f"d_w diff {v['rel_diff_vs_dense']:.0e}"))
        else:
            rows.append((f"check=False, backend={be}", v, "", ""))
    print(C.table(rows, ["case", "median", "target", ""]))
    print("  where the time goes (cumulative, check=False):",
          ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in c["parts"].items()),
          "| calls:", c["calls"])
    C.print_profile(c["profile"], "(c) profile of find_threshold(check=False)")


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report, add_args=TH.add_method))
