"""Benchmark: a 30-point tau scan (issues 4 and 9).

Measured in one run, on this machine (2 shared cores; numbers are noisy, the
ratios are what to read):

* the 30-point tau scan at default resolution (N = 48, N_base = 96, modes
  2..14, resolution check on), serial, with continuation along tau, with
  method='newton' (the default; target <= 2.5 s) and method='sweep' in the
  same run (their ratio);
* the same with every point started cold (``chain=1``): what continuation
  saves;
* the same scan under ``mpiexec -n 2`` against ``-n 1`` (the speed-up of two
  ranks), through the command line.

Run: ``.venv/bin/python benchmarks/bench_scan.py [--points 30]``; writes
benchmarks/results/bench_scan.json.  BLAS is limited to one thread.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from basestates import Problem  # noqa: E402
from stability.scans import scan  # noqa: E402


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def cli_scan(ranks, points, out):
    mpiexec = shutil.which("mpiexec") or str(Path(sys.executable).parent / "mpiexec")
    cmd = [sys.executable, "-m", "stability", "scan", "--tau", f"0:2:{points}",
           "--a-over-lg", "33.5", "--nu", "0.47", "--x0", "0.32", "--out", out, "--no-progress"]
    if ranks > 1:
        cmd = [mpiexec, "-n", str(ranks), *cmd]
    t = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT,
                   env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=30)
    ap.add_argument("--quick", action="store_true", help="6 points, as a smoke test")
    ap.add_argument("--threads", default="1", help="(accepted for run_all; BLAS is pinned to 1)")
    ap.add_argument("--repeat", type=int, default=1, help="(accepted for run_all; one run)")
    args = ap.parse_args()
    n = 6 if args.quick else args.points
    base = Problem(nu=0.47, x0=0.32, A=33.5)
    grid = {"tau": np.linspace(0.0, 2.0, n)}
    res = {"points": n, "machine": "2 cores, shared", "blas_threads": 1}
    res["serial_continued_s"], table = timed(lambda: scan(base, grid, progress=False))
    res["serial_sweep_s"], sweep = timed(lambda: scan(base, grid, progress=False,
                                                      method="sweep"))
    res["newton_vs_sweep"] = res["serial_sweep_s"] / res["serial_continued_s"]
    res["same_as_sweep"] = bool(np.array_equal(table.column("m"), sweep.column("m")) and np.allclose(
        table.column("d_w_over_h"), sweep.column("d_w_over_h"), rtol=1e-6, atol=0))
    res["serial_cold_s"], cold = timed(lambda: scan(base, grid, progress=False, chain=1))
    res["continuation_saving"] = res["serial_cold_s"] / res["serial_continued_s"]
    res["same_thresholds"] = bool(np.allclose(table.column("d_w_over_h"), cold.column("d_w_over_h"),
                                              rtol=1e-7))
    with tempfile.TemporaryDirectory() as tmp:
        try:
            res["cli_1_rank_s"] = cli_scan(1, n, os.path.join(tmp, "a.csv"))
            res["cli_2_ranks_s"] = cli_scan(2, n, os.path.join(tmp, "b.csv"))
            res["mpi_speedup_2_ranks"] = res["cli_1_rank_s"] / res["cli_2_ranks_s"]
        except (subprocess.CalledProcessError, FileNotFoundError) as exc:
            res["mpi"] = f"skipped: {exc}"
    res["per_point_s"] = res["serial_continued_s"] / n
    res["target_serial_s"] = 2.5
    res["verdict"] = "met" if res["serial_continued_s"] <= 2.5 else "MISSED"
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "bench_scan.json").write_text(json.dumps(res, indent=2))
    width = max(len(k) for k in res)
    for k, v in res.items():
        print(f"{k:<{width}}  {v:.3f}" if isinstance(v, float) else f"{k:<{width}}  {v}")


if __name__ == "__main__":
    main()
