"""Run every benchmark, each in its own interpreter, and summarise.

    .venv/bin/python benchmarks/run_all.py [--quick] [--threads N] [--skip-bvp]

Each script writes benchmarks/results/NAME.json; this one also writes
benchmarks/results/run_all.json (the per-script wall times, exit codes and
the headline numbers against their targets).  Nothing is asserted: a missed
target is printed as MISSED, it does not fail the run.
"""
from __future__ import annotations

import _common as C

import json
import subprocess
import sys
import time

SCRIPTS = ("bench_basestate.py", "bench_threshold.py", "bench_scan.py")


def headline() -> list:
    rows = []
    try:
        b = json.loads((C.RESULTS / "bench_basestate.json").read_text())
        rows += [
            ("base state: Newton 15.5 -> 16, N = 64", 1e3 * b["newton"]["time"]["median"], "ms",
             "< 20 ms", b["newton"]["verdict"]),
            ("base state: continuation 0.1..40, N = 64", 1e3 * b["continuation"]["time"]["median"],
             "ms", "< 1 s", b["continuation"]["verdict"]),
            ("solve_bvp / spectral, one solve at 16", b["solve_bvp"]["single"]["ratio_vs_spectral"],
             "x", ">= 50x", b["solve_bvp"]["single"]["verdict"]),
            ("solve_bvp / spectral, continuation to 40",
             b["solve_bvp"]["continuation"]["ratio_vs_spectral"], "x", "", ""),
        ]
    except (OSError, KeyError, ValueError):
        pass
    try:
        t = json.loads((C.RESULTS / "bench_threshold.json").read_text())
        if "a_eigensolve" in t:
            a = t["a_eigensolve"]
            rows.append(("eigen-solve N = 64 dense (smallest)", 1e3 * a["time_smallest"]["median"],
                         "ms", "< 10 ms", a["verdict"]))
        if "b_root" in t:
            b = t["b_root"]
            rows += [("d_w(7) root (Brent, 8 evals)", 1e3 * b["time_root"]["median"], "ms",
                      "< 100 ms", b["verdict_root"]),
                     ("threshold(modes=[7])", 1e3 * b["time_threshold_modes7"]["median"], "ms",
                      "< 100 ms", b["verdict_threshold_modes7"])]
        if "c_threshold" in t:
            c = t["c_threshold"]
            rows += [("threshold m = 3..14, check=False", c["time_check_false"]["median"], "s",
                      "< 0.5 s", c["verdict_check_false"]),
                     ("threshold m = 3..14, check=True", c["time_check_true"]["median"], "s",
                      "< 0.5 s", c["verdict_check_true"])]
        if "e_bvp_reference" in t:
            e = t["e_bvp_reference"]
            rows.append(("solve_bvp threshold / spectral", e["ratio"], "x", ">= 100x",
                         e["verdict"]))
    except (OSError, KeyError, ValueError):
        pass
    return rows


def main():
    p = C.parser(__doc__.splitlines()[1])
    p.add_argument("--skip-bvp", action="store_true")
    p.add_argument("--summary-only", action="store_true",
                   help="do not run anything: summarise the existing results/*.json")
    p.add_argument("--markdown", action="store_true", help="print the summary as Markdown")
    args = p.parse_args()
    if args.summary_only:
        rows = headline()
        if args.markdown:
            print("| measure | value | target | verdict |\n| --- | --- | --- | --- |")
            for r in rows:
                print(f"| {r[0]} | {r[1]:.3g} {r[2]} | {r[3]} | {r[4]} |")
        else:
            print(C.table([(r[0], f"{r[1]:.3g} {r[2]}", r[3], r[4]) for r in rows],
                          ["measure", "value", "target", ""]))
        return 0
    passthrough = ["--threads", str(args.threads)]
    if args.quick:
        passthrough.append("--quick")
    if args.repeat:
        passthrough += ["--repeat", str(args.repeat)]
    runs = []
    for script in SCRIPTS:
        cmd = [sys.executable, str(C.HERE / script)] + passthrough
        if args.skip_bvp and script == "bench_threshold.py":
            cmd.append("--skip-bvp")
        print(f"\n=== {' '.join(cmd[1:])}", flush=True)
        t0 = time.perf_counter()
        rc = subprocess.call(cmd, cwd=str(C.ROOT))
        runs.append(dict(script=script, rc=rc, seconds=time.perf_counter() - t0))
    rows = headline()
    print("\n=== summary (medians; machine: see README, numbers are noisy)")
    print(C.table([(r[0], f"{r[1]:.3g} {r[2]}", r[3], r[4]) for r in rows],
                  ["measure", "value", "target", ""]))
    print(C.table([(r["script"], r["rc"], f"{r['seconds']:.1f} s") for r in runs],
                  ["script", "rc", "wall"]))
    C.write_json("run_all", dict(environment=C.environment(), runs=runs,
                                 headline=[dict(measure=r[0], value=r[1], unit=r[2],
                                                target=r[3], verdict=r[4]) for r in rows]),
                 None)
    return max(r["rc"] for r in runs)


if __name__ == "__main__":
    sys.exit(main())
