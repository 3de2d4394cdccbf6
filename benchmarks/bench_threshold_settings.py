"""Benchmark: find_threshold() with other values of its public parameters.

    .venv/bin/python benchmarks/bench_threshold_settings.py [--quick] [--method newton|sweep]

find_threshold(problem, modes=range(3, 15), check=False, **settings) for the
defaults and N_base, xtol, ratio (the sweep's grid step; no effect on 'newton'), N:
time and the error of d_w against the high-resolution spectral reference
(N = 96, N_base = 160; quick: 64, 128).  ``--method`` default 'newton' (the README's
table was measured with the sweep, before issue 9).  Do any reach the 0.5 s target?
Writes benchmarks/results/bench_threshold_settings.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

from stability import find_threshold

NAME = "bench_threshold_settings"
#: find_threshold() settings tried (its public parameters only)
SETTINGS = ({}, dict(N_base=64), dict(N_base=80), dict(xtol=1e-8), dict(ratio=1.3),
            dict(N_base=80, xtol=1e-8, ratio=1.3), dict(N_base=80, xtol=1e-8, ratio=1.3, N=40))


def measure(args):
    rep = args.repeat or (2 if args.quick else 5)
    meth = args.method
    ref = TH.reference(args.quick)
    ref_d_w = ref["d_w"]
    rows = []
    for kw in SETTINGS:
        row = dict(settings=kw)
        try:
            r = find_threshold(TH.PROBLEM, modes=TH.MODES, check=False, method=meth, **kw)
            t = C.timeit(lambda: find_threshold(TH.PROBLEM, modes=TH.MODES, check=False,
                                                method=meth, **kw), repeat=rep, warmup=0)
            row.update(time=t, m=r.m, d_w=r.d_w_over_h,
                       rel_error_vs_reference=abs(r.d_w_over_h - ref_d_w) / ref_d_w,
                       verdict=C.verdict(t["median"], TH.TARGETS["threshold_s"]))
        except Exception as exc:  # noqa: BLE001
            row["error"] = f"{type(exc).__name__}: {str(exc)[:160]}"
        rows.append(row)
    return {"f_settings": dict(method=meth, reference=ref, reference_d_w=ref_d_w, rows=rows,
                               target_s=TH.TARGETS["threshold_s"])}


def report(out):
    f = out["f_settings"]
    print(f"\n(f) find_threshold(m = 3..14, check=False, method={f['method']!r}) with other "
          f"public settings (reference d_w/h = {f['reference_d_w']:.10g}, N = "
          f"{f['reference']['N']}, N_base = {f['reference']['N_base']})")
    rows = []
    for r in f["rows"]:
        name = ", ".join(f"{k}={v:g}" for k, v in r["settings"].items()) or "defaults"
        if "error" in r:
            rows.append((name, "-", "-", r["error"][:70], ""))
        else:
            rows.append((name, C.ms(r["time"]["median"]), r["m"],
                         f"{r['rel_error_vs_reference']:.1e}", r["verdict"]))
    print(C.table(rows, ["settings", "median", "m*", "d_w rel err",
                         f"< {f['target_s']:g} s"]))


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report, add_args=TH.add_method))
