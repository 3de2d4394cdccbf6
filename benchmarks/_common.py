"""Shared helpers of the benchmark scripts (timing, environment, output).

Import this module *before* numpy: it pins the BLAS thread count (default 1,
``--threads N`` or ``SHEET_BENCH_THREADS`` to change it) because on the shared
2-core machine a multi-threaded OpenBLAS competing with other jobs makes the
small (100-400) dense solves of this package 5-20x slower and very noisy.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results"
PETSC_LOG = Path("/tmp/petsc_build.log")


def _early_threads() -> str:
    """Thread count from argv/env, applied before numpy is imported."""
    val = os.environ.get("SHEET_BENCH_THREADS", "1")
    argv = sys.argv
    for i, a in enumerate(argv):
        if a == "--threads" and i + 1 < len(argv):
            val = argv[i + 1]
        elif a.startswith("--threads="):
            val = a.split("=", 1)[1]
    if val != "default":
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ[var] = val
    return val


THREADS = _early_threads()
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402


def parser(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--threads", default=THREADS,
                   help="BLAS threads (default 1; 'default' leaves OpenBLAS alone)")
    p.add_argument("--repeat", type=int, default=None,
                   help="override the number of timing repeats (fast cases)")
    p.add_argument("--quick", action="store_true",
                   help="fewer repeats and smaller reference runs (smoke test)")
    p.add_argument("--out", default=None, help="JSON output path (default results/NAME.json)")
    return p


def timeit(fn, repeat: int = 15, warmup: int = 1) -> dict:
    """Median (and min/max) wall time of ``fn()`` over ``repeat`` calls, seconds."""
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return dict(median=statistics.median(ts), min=min(ts), max=max(ts), repeat=repeat,
                samples=ts)


def petsc_build_state() -> str:
    """'finished rc=N', 'running' or 'no log' for the background PETSc build."""
    if not PETSC_LOG.exists():
        return "no log"
    try:
        with open(PETSC_LOG, "rb") as fh:
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - 4000))
            tail = fh.read().decode("utf-8", "replace")
    except OSError:
        return "unreadable"
    lines = [ln.strip() for ln in tail.splitlines() if ln.strip()]
    if lines:
        m = re.search(r"rc\s*=\s*(-?\d+)", lines[-1])
        if m:
            return f"finished rc={m.group(1)}"
    return "running"


def git_state() -> dict:
    """Commit of the package code measured, and whether the work tree differs from it."""
    import subprocess
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                              capture_output=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "basestates", "stability"],
                               cwd=ROOT, text=True, capture_output=True, timeout=10).stdout.strip()
        return dict(commit=head or None, package_modified=bool(dirty))
    except (OSError, subprocess.SubprocessError):
        return dict(commit=None, package_modified=None)


def environment() -> dict:
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    import scipy
    from stability.eigen import slepc_available
    return dict(python=platform.python_version(), numpy=np.__version__,
                scipy=scipy.__version__, machine=platform.machine(),
                cpus=os.cpu_count(), blas_threads=THREADS, loadavg=load,
                petsc_build=petsc_build_state(), slepc=slepc_available(), git=git_state(),
                started=time.strftime("%Y-%m-%d %H:%M:%S"))


def write_json(name: str, data: dict, out: str | None = None) -> Path:
    path = Path(out) if out else RESULTS / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    data = dict(data)
    env = data.get("environment", {})
    env["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    env["petsc_build_at_end"] = petsc_build_state()
    try:
        env["loadavg_at_end"] = os.getloadavg()
    except OSError:
        pass
    data["environment"] = env

    def default(o):
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, np.bool_):
            return bool(o)
        raise TypeError(type(o).__name__)

    path.write_text(json.dumps(data, indent=2, default=default) + "\n")
    return path


def ms(t: float) -> str:
    return f"{1e3 * t:9.2f} ms"


def table(rows, headers) -> str:
    """A plain text table."""
    cells = [[str(h) for h in headers]] + [[str(c) for c in r] for r in rows]
    w = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    line = "  ".join("-" * x for x in w)
    out = ["  ".join(c.rjust(w[i]) for i, c in enumerate(cells[0])), line]
    out += ["  ".join(c.rjust(w[i]) for i, c in enumerate(r)) for r in cells[1:]]
    return "\n".join(out)


def verdict(value: float, target: float, kind: str = "max") -> str:
    """'met' / 'MISSED' against a target (max: value <= target; min: value >= target)."""
    ok = value <= target if kind == "max" else value >= target
    return "met" if ok else "MISSED"


def profile_rows(fn) -> tuple:
    """cProfile of one call of fn: (total seconds, every function as a JSON-able row)."""
    import cProfile
    import pstats
    pr = cProfile.Profile()
    pr.enable()
    fn()
    pr.disable()
    st = pstats.Stats(pr)
    rows = []
    for func, (cc, nc, tt, ct, _) in st.stats.items():
        fname, line, name = func
        short = fname.replace(str(ROOT) + "/", "")
        short = re.sub(r".*site-packages/", "", short)
        rows.append(dict(function=f"{short}:{line}({name})", ncalls=nc, tottime=tt,
                         cumtime=ct))
    return st.total_tt, rows


def top(total: float, rows: list, n: int = 10, key: str = "tottime") -> dict:
    """The n rows of :func:`profile_rows` with the largest ``key`` (tottime or cumtime)."""
    return dict(total=total, sort=key, top=sorted(rows, key=lambda r: -r[key])[:n])


def profile_top(fn, n: int = 10, sort: str = "cumulative") -> dict:
    """cProfile of one call of fn: the top n functions as JSON-able rows."""
    total, rows = profile_rows(fn)
    return top(total, rows, n, "cumtime" if sort == "cumulative" else "tottime")


def start(name: str) -> dict:
    """environment() and the one-line banner every script prints first."""
    env = environment()
    print(f"{name}: {env['cpus']} CPUs, BLAS threads {env['blas_threads']}, load "
          f"{env['loadavg']}, PETSc build: {env['petsc_build']}, SLEPc: {env['slepc']}",
          flush=True)
    return env


def print_profile(prof: dict, title: str) -> None:
    print(f"\n{title}: cProfile total {prof['total'] * 1e3:.1f} ms (sorted by {prof['sort']})")
    print(table([(f"{r['cumtime'] * 1e3:.1f}", f"{r['tottime'] * 1e3:.1f}", r["ncalls"],
                  r["function"]) for r in prof["top"]],
                ["cum ms", "own ms", "calls", "function"]))
