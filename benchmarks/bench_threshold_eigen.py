"""Benchmark: one eigen-solve, coupled model, m = 7, N = 64, dense (stability.smallest).

    .venv/bin/python benchmarks/bench_threshold_eigen.py [--quick] [--repeat N] [--threads N]

smallest(state16, 7, model='coupled', N=64) split into assemble(), the QZ
(eigen.solve dense, with vectors) and the rest; plus QZ without vectors and
eigvals(B^-1 A) for comparison, and a cProfile of 20 calls.  Target < 10 ms.
Writes benchmarks/results/bench_threshold_eigen.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

import numpy as np
import scipy.linalg as sla

from stability import assemble, eigen, smallest

NAME = "bench_threshold_eigen"


def measure(args):
    rep = args.repeat or (5 if args.quick else 30)
    state = TH.state16()
    m, N, model = 7, 64, TH.MODEL
    t_all = C.timeit(lambda: smallest(state, m, model=model, N=N), repeat=rep, warmup=2)
    t_asm = C.timeit(lambda: assemble(state, m, model=model, N=N), repeat=rep, warmup=1)
    P = assemble(state, m, model=model, N=N)
    t_qz = C.timeit(lambda: eigen.solve(P.lhs, P.rhs, backend="dense"), repeat=rep, warmup=1)
    # for comparison only (not what the toolkit does): values without vectors, and the
    # standard problem B^-1 A
    t_qz_vals = C.timeit(lambda: sla.eig(P.lhs, P.rhs, right=False), repeat=rep, warmup=1)
    t_std = C.timeit(lambda: sla.eigvals(np.linalg.solve(P.rhs, P.lhs)), repeat=rep, warmup=1)
    pair = smallest(state, m, model=model, N=N)
    total, rows = C.profile_rows(lambda: [smallest(state, m, model=model, N=N)
                                          for _ in range(20)])
    target = TH.TARGETS["eig_ms"]
    return {"a_eigensolve": dict(
        m=m, N=N, model=model, delta=state.delta, N_base=state.N,
        lambda_min=pair.value, rejected=pair.rejected, size=P.lhs.shape[0],
        time_smallest=t_all, time_assemble=t_asm, time_qz_with_vectors=t_qz,
        time_qz_values_only=t_qz_vals, time_standard_eig_B_inv_A=t_std,
        time_rest=t_all["median"] - t_asm["median"] - t_qz["median"],
        profile_x20=C.top(total, rows), target_ms=target,
        verdict=C.verdict(1e3 * t_all["median"], target))}


def report(out):
    a = out["a_eigensolve"]
    print(f"\n(a) one eigen-solve: coupled, m = 7, N = 64 (reduced pencil {a['size']}x"
          f"{a['size']}), base state d/h = {a['delta']:g} at N_base = {a['N_base']}")
    rows = [("smallest() total", C.ms(a["time_smallest"]["median"]), f"< {a['target_ms']:g} ms",
             a["verdict"]),
            ("  assemble()", C.ms(a["time_assemble"]["median"]), "", ""),
            ("  QZ eig(A, B) with vectors", C.ms(a["time_qz_with_vectors"]["median"]), "", ""),
            ("  rest (mode tails, sorting)", C.ms(a["time_rest"]), "", ""),
            ("  [QZ values only]", C.ms(a["time_qz_values_only"]["median"]), "", ""),
            ("  [eigvals(B^-1 A)]", C.ms(a["time_standard_eig_B_inv_A"]["median"]), "", "")]
    print(C.table(rows, ["case", "median", "target", ""]))
    print(f"  lambda_min = {a['lambda_min']:.10g} ({a['rejected']} rejected)")
    C.print_profile(a["profile_x20"], "(a) profile of 20 smallest() calls")


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report))
