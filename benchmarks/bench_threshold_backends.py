"""Benchmark: the eigen backends (dense QZ, ARPACK, SLEPc) as N grows.

    .venv/bin/python benchmarks/bench_threshold_backends.py [--quick] [--threads N]

At d/h = 16, m = 7, k = 8, target 0, for N = 32, 64, 128, 256, 384 (quick: up to
128): the reduced pencil (P.lhs, P.rhs) and the unreduced pencil (K, M) = P.full
through stability.eigen.solve with backends dense, sparse (ARPACK) and slepc, plus
two SLEPc variants on (K, M): K passed as scipy.sparse (AIJ, PETSc's own LU) and
-st_pc_type svd.  The SLEPc columns are skipped when SLEPc is not installed.
Accuracy is the relative error of the eigenvalue nearest lambda_min against the
converged dense N = 64 value.
Writes benchmarks/results/bench_threshold_backends.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

import numpy as np
import scipy.sparse as sp

from stability import assemble, eigen, smallest

NAME = "bench_threshold_backends"
M = 7
SCALING_N = (32, 64, 128, 256, 384)
#: SLEPc variants tried on the unreduced pencil (K, M): (PETSc options, pass K as
#: scipy.sparse).  Before commit 99c80c4 eigen._slepc always built AIJ matrices and
#: failed on (K, M) with "Matrix is missing diagonal entries" (PETSc's own LU needs the
#: diagonal stored and does not pivot; K has zero diagonals on its boundary rows).
#: Since 99c80c4 dense input becomes a dense PETSc matrix (LAPACK pivoted LU) and
#: sparse input AIJ with the diagonal stored and a nonzero-diagonal reordering.
SLEPC_VARIANTS = {
    "full_slepc": (None, False),          # dense K: MATSEQDENSE, pivoted LU
    "full_slepc_aij": (None, True),       # sparse K: AIJ, PETSc LU, no pivoting
    "full_slepc_svd": ({"st_pc_type": "svd"}, False),
}
KEYS = ["reduced_dense", "reduced_sparse", "reduced_slepc", "full_dense", "full_sparse",
        "full_slepc", "full_slepc_aij", "full_slepc_svd"]


def clear_petsc_options(options):
    """eigen._slepc writes options into PETSc's global database and leaves them there."""
    if not options:
        return
    from petsc4py import PETSc
    db = PETSc.Options()
    for key in options:
        try:
            db.delValue(key)
        except Exception:  # noqa: BLE001
            pass


def error_text(exc):
    cause = exc.__cause__ or exc.__context__
    msg = f"{type(exc).__name__}: {exc}"
    if cause is not None:
        lines = [ln.strip() for ln in str(cause).splitlines() if ln.strip()]
        msg = f"{type(cause).__name__}: " + " | ".join(lines[-2:] if len(lines) > 1 else lines)
    return msg[:240]


def measure(args):
    state = TH.state16()
    model = TH.MODEL
    have_slepc = eigen.slepc_available()
    rows = []
    # converged reference for the accuracy columns: dense QZ on the reduced pencil at N = 64
    lam_ref = smallest(state, M, model=model, N=64).value
    Ns = SCALING_N[:3] if args.quick else SCALING_N
    for N in Ns:
        reps = 7 if N <= 64 else (3 if N <= 128 else 1)
        if args.quick:
            reps = min(reps, 2)
        if args.repeat:
            reps = args.repeat
        row = dict(N=N, repeat=reps)
        row["time_assemble"] = C.timeit(lambda: assemble(state, M, model=model, N=N),
                                        repeat=reps, warmup=0)["median"]
        P = assemble(state, M, model=model, N=N, full=True)
        K, Mm = P.full
        row["size_reduced"], row["size_full"] = P.lhs.shape[0], K.shape[0]
        row["nnz_full_fraction"] = float(np.count_nonzero(K)) / K.size
        ref = smallest(state, M, model=model, N=N)
        row["lambda_min_dense"] = ref.value
        row["time_smallest_dense"] = C.timeit(lambda: smallest(state, M, model=model, N=N),
                                              repeat=reps, warmup=0)["median"]
        cases = [("reduced_dense", "dense", P.lhs, P.rhs, None),
                 ("reduced_sparse", "sparse", P.lhs, P.rhs, None),
                 ("reduced_slepc", "slepc", P.lhs, P.rhs, None),
                 ("full_dense", "dense", K, Mm, None),
                 ("full_sparse", "sparse", K, Mm, None)]
        for key, (opts, aij) in SLEPC_VARIANTS.items():
            cases.append((key, "slepc", sp.csr_matrix(K) if aij else K,
                          sp.csr_matrix(Mm) if aij else Mm, opts))
        for key, backend, A, B, opts in cases:
            if backend == "slepc" and not have_slepc:
                row[key] = "skipped: SLEPc not installed"
                continue
            try:
                spec = eigen.solve(A, B, backend=backend, k=8, target=0.0, options=opts)
                t = C.timeit(lambda: eigen.solve(A, B, backend=backend, k=8, target=0.0,
                                                 options=opts),
                             repeat=reps, warmup=0)["median"]
                vals = spec.values
                near = vals[np.argmin(np.abs(vals - ref.value))] if vals.size else np.nan
                row[key] = dict(time=t, nvals=int(vals.size),
                                rel_diff_lambda=float(abs(near - lam_ref) / abs(lam_ref)),
                                rel_diff_same_N_dense=float(abs(near - ref.value) / abs(ref.value)))
            except Exception as exc:  # noqa: BLE001
                row[key] = "error: " + error_text(exc)
            finally:
                if backend == "slepc":
                    clear_petsc_options(opts)
        rows.append(row)
        print(f"  (d) N = {N} done", flush=True)
    return {"d_scaling": dict(
        m=M, model=model, delta=state.delta, k=8, target=0.0, slepc=have_slepc,
        lambda_ref_N64=lam_ref, rows=rows,
        slepc_variants={k: dict(options=v[0], scipy_sparse_input=v[1])
                        for k, v in SLEPC_VARIANTS.items()},
        note=None if have_slepc else "skipped: SLEPc not installed (slepc4py/petsc4py "
        "not importable); dense and ARPACK columns measured")}


def report(out):
    d = out["d_scaling"]
    print(f"\n(d) eigen backends vs N (coupled, m = 7, d/h = {d['delta']:g}, k = 8, target 0); "
          "times in ms, [rel. error of lambda_min]")

    def cell(v):
        if isinstance(v, dict):
            return f"{1e3 * v['time']:.1f} [{v['rel_diff_lambda']:.0e}]"
        return "skipped" if "skipped" in str(v) else "error"
    rows = [[r["N"], f"{r['size_reduced']}/{r['size_full']}",
             f"{1e3 * r['time_assemble']:.1f}", f"{1e3 * r['time_smallest_dense']:.1f}"]
            + [cell(r[k]) for k in KEYS] for r in d["rows"]]
    print(C.table(rows, ["N", "size red/full", "assemble", "smallest()"] + KEYS))
    print(f"  accuracy in [] relative to lambda_min = {d['lambda_ref_N64']:.10g} "
          "(dense, reduced, N = 64)")
    if d["note"]:
        print("  " + d["note"])
    errs = {r[k] for r in d["rows"] for k in KEYS if isinstance(r.get(k), str)
            and r[k].startswith("error")}
    for e in sorted(errs):
        print("  " + e)
    print("  full_slepc: eigen.solve(K, M, 'slepc') with dense K; _aij: K as scipy.sparse "
          "(AIJ, PETSc LU); _svd: dense K with -st_pc_type svd")


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report))
