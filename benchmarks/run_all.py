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

#: the threshold benchmarks, one script per measured part (they were bench_threshold.py
#: parts a..g); bench_threshold_bvp.py is the one --skip-bvp leaves out
THRESHOLD_SCRIPTS = ("bench_threshold_eigen.py", "bench_threshold_root.py",
                     "bench_threshold_search.py", "bench_threshold_backends.py",
                     "bench_threshold_bvp.py", "bench_threshold_settings.py",
                     "bench_threshold_methods.py")
SCRIPTS = ("bench_basestate.py",) + THRESHOLD_SCRIPTS + ("bench_scan.py",)
BVP_SCRIPTS = ("bench_threshold_bvp.py",)


def _load(name: str) -> dict:
    """results/NAME.json, or {} when that script has not been run."""
    try:
        return json.loads((C.RESULTS / f"{name}.json").read_text())
    except (OSError, ValueError):
        return {}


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
        a = _load("bench_threshold_eigen").get("a_eigensolve")
        if a:
            rows.append(("eigen-solve N = 64 dense (smallest)", 1e3 * a["time_smallest"]["median"],
                         "ms", "< 10 ms", a["verdict"]))
        b = _load("bench_threshold_root").get("b_root")
        if b:
            s, n = b["sweep_root"], b["newton_root"]
            rows += [(f"d_w(7) root, sweep (Brent, {s['evaluations']} evals)",
                      1e3 * s["time"]["median"], "ms", "< 100 ms", s["verdict"]),
                     (f"d_w(7) root, newton ({n['evaluations']} evals)",
                      1e3 * n["time"]["median"], "ms", "< 100 ms", n["verdict"])]
            for meth, v in b["threshold_modes7"].items():
                rows.append((f"threshold(modes=[7]), {meth}", 1e3 * v["time"]["median"], "ms",
                             "< 100 ms", v["verdict"]))
        c = _load("bench_threshold_search").get("c_threshold")
        if c:
            rows += [(f"threshold m = 3..14, check=False, {c['method']}",
                      c["time_check_false"]["median"], "s", "< 0.5 s", c["verdict_check_false"]),
                     (f"threshold m = 3..14, check=True, {c['method']}",
                      c["time_check_true"]["median"], "s", "< 0.5 s", c["verdict_check_true"])]
        e = _load("bench_threshold_bvp").get("e_bvp_reference")
        if e:
            rows.append(("one lambda_min near d_w, solve_bvp / spectral",
                         e["per_evaluation"]["ratio"], "x", "", ""))
        g = _load("bench_threshold_methods").get("g_newton")
        if g:
            for name, r in g["cases"].items():
                rows += [(f"newton threshold, {name.split(',')[0]}",
                          r["newton"]["time"]["median"], "s", "<= 0.12 s", r["verdict_time"]),
                         (f"sweep / newton, {name.split(',')[0]}", r["ratio"], "x", ">= 5x",
                          r["verdict_ratio"])]
    except (KeyError, TypeError):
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
        if args.skip_bvp and script in BVP_SCRIPTS:
            print(f"\n=== {script}: skipped (--skip-bvp)", flush=True)
            continue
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
