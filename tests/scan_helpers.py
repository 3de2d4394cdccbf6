"""Shared helpers of test_scan / test_mpi: run the toolkit in a subprocess.

Scans run in subprocesses with single-threaded BLAS: on a small shared
machine threaded OpenBLAS is up to 20x slower, and the thread count must be
the same in runs whose files are compared bit for bit (see stability.scan).
"""
from __future__ import annotations

import csv
import io
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: a small, fast scan: 3 points, 5 modes, coarse grids (about 1 s per point)
SMALL = ["--a-over-lg", "33.5", "--nu", "0.47", "--x0", "0.32", "--modes", "5:9",
         "--N", "32", "--N-base", "64", "--no-progress"]


def env() -> dict:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    # MKL_CBWR: an MKL-linked numpy gives the same bits in every process
    e.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1",
             MKL_CBWR="COMPATIBLE")
    return e


def run(args, cwd, launcher=(), check=True, timeout=600) -> subprocess.CompletedProcess:
    """``python <args>`` (optionally behind a launcher such as mpiexec)."""
    proc = subprocess.run([*launcher, sys.executable, *args], cwd=cwd, env=env(),
                          capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"{args} failed ({proc.returncode}):\n{proc.stdout}\n"
                             f"{proc.stderr}")
    return proc


def scan_cli(args, cwd, **kw) -> subprocess.CompletedProcess:
    return run(["-m", "stability", "scan", *args], cwd, **kw)


def csv_without(path, drop=("seconds",)) -> str:
    """The CSV text with the timing column removed (comments kept)."""
    text = Path(path).read_text()
    comments = [line for line in text.splitlines() if line.startswith("#")]
    body = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    rows = list(csv.reader(io.StringIO(body)))
    keep = [j for j, c in enumerate(rows[0]) if c not in drop]
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r in rows:
        w.writerow([r[j] for j in keep])
    return "\n".join(comments) + "\n" + out.getvalue()
