"""Benchmark: the nonlinear 2-D branch (issue 11).

(a) the m = 7 branch of the Fig. 2 sheet, frictionless, from 0.8 d_w to
1.5 d_w (28 lifts) at the default resolution: wall time against the target
of 10 minutes, Newton iterations, arclength points; (b) the convergence of
F, the amplitude and R_max at d = 1.3 d_w in n_in and n_theta (the study of
docs/postbuckling.md section 5); (c) the same branch at n_theta = 10, the
resolution whose state at 1.5 d_w nearly passes the resolution check
(postbuckling.refine), against issue 17's target of 2 minutes, and that check
at 1.5 d_w; (d) the same branch with adaptive resolution (n_theta up to 16,
n_in up to 96) against the same target, and the check at 1.5 d_w; (e) the
same in the angular Galerkin form with the 3/2 rule (``dealias``).  Nothing
is asserted: a missed target is printed MISSED.

Run: ``.venv/bin/python benchmarks/bench_postbuckling.py [--quick]``; writes
``benchmarks/results/bench_postbuckling.json``.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time

import numpy as np

from postbuckling import DEFAULTS, follow
from postbuckling.continuation import discretisation
from postbuckling.refine import resolution_check
from postbuckling.validate import FIG2
from stability import find_threshold

NAME = "bench_postbuckling"
TARGET_SECONDS = 600.0
#: issue 17: the branch 0.8-1.5 d_w at a resolution that resolves it
TARGET_RESOLVED_SECONDS = 120.0
RESOLUTIONS = [(48, 6), (56, 6), (64, 6), (80, 6), (64, 4), (64, 8), (64, 10)]


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    d_w = find_threshold(FIG2).d_w_over_h
    lifts = np.linspace(0.8 * d_w, 1.5 * d_w, 28)
    t0 = time.perf_counter()
    b = follow(FIG2, 7, lifts, DEFAULTS if not args.quick else DEFAULTS.with_(n_in=40))
    wall = time.perf_counter() - t0
    its = sum(s.iterations for s in b.steps)
    print(f"(a) m = 7 branch 0.8-1.5 d_w, {len(lifts)} lifts, {len(b.path)} arclength points: "
          f"{wall:.1f} s ({C.verdict(wall, TARGET_SECONDS)} target {TARGET_SECONDS:.0f} s), "
          f"converged {b.converged}, d_w/h {b.d_w_over_h:.5f} (linear {d_w:.5f}), "
          f"{its} landing iterations")
    out = dict(env=C.environment(), target_seconds=TARGET_SECONDS,
               branch=dict(seconds=wall, lifts=len(lifts), path=len(b.path),
                           converged=b.converged, d_w_over_h=b.d_w_over_h,
                           linear_d_w_over_h=d_w, supercritical=b.supercritical,
                           amplitude_coefficient=b.amplitude_coefficient,
                           steps=[s.to_dict() for s in b.steps]))
    rows, conv = [], []
    for n_in, n_theta in (RESOLUTIONS[:2] if args.quick else RESOLUTIONS):
        s = DEFAULTS.with_(n_in=n_in, n_theta=n_theta)
        t0 = time.perf_counter()
        st = follow(FIG2, 7, [1.1 * d_w, 1.3 * d_w], s).steps[-1]
        t = time.perf_counter() - t0
        rows.append([n_in, n_theta, f"{st.F_tilde:.6f}", f"{st.amplitude_over_h:.6f}",
                     f"{st.R_max_over_lg:.6f}", f"{t:.1f}"])
        conv.append(dict(n_in=n_in, n_theta=n_theta, F_tilde=st.F_tilde,
                         amplitude_over_h=st.amplitude_over_h, R_max=st.R_max_over_lg,
                         seconds=t))
    print(f"(b) convergence at d = 1.3 d_w = {1.3 * d_w:.4f} h (n_out = {DEFAULTS.n_out})")
    print(C.table(rows, ["n_in", "n_theta", "F~", "a/h", "R_max/l_g", "s"]))
    out["convergence"] = conv
    if not args.quick:
        s = DEFAULTS.with_(n_theta=10)
        t0 = time.perf_counter()
        b10 = follow(FIG2, 7, lifts, s)
        wall10 = time.perf_counter() - t0
        last = b10.steps[-1]
        t0 = time.perf_counter()
        check = resolution_check(discretisation(FIG2, 7, s), last.q, last.d_over_h, s)
        t_check = time.perf_counter() - t0
        print(f"(c) the branch at n_theta = 10: {wall10:.1f} s "
              f"({C.verdict(wall10, TARGET_RESOLVED_SECONDS)} target "
              f"{TARGET_RESOLVED_SECONDS:.0f} s), steps converged "
              f"{sum(x.converged for x in b10.steps)}/{len(b10.steps)}; resolution check at "
              f"d/h = {last.d_over_h:.4g} against {check.n_in}, {check.n_out}, "
              f"{check.n_theta} ({t_check:.1f} s): {check.to_dict()}, missed "
              f"{[name for name, *_ in check.failed()]}")
        out["resolved_branch"] = dict(seconds=wall10, n_theta=10,
                                      target_seconds=TARGET_RESOLVED_SECONDS,
                                      converged_steps=sum(x.converged for x in b10.steps),
                                      steps=len(b10.steps), check=check.to_dict(),
                                      check_seconds=t_check)
    for part, dealias in (("d", False), ("e", True)):
        if args.quick:
            break
        s = DEFAULTS.with_(n_theta_max=16, n_in_max=96, dealias=dealias)
        t0 = time.perf_counter()
        ba = follow(FIG2, 7, lifts, s)
        wall_a = time.perf_counter() - t0
        last = ba.steps[-1]
        check = resolution_check(ba.grid(last), last.q, last.d_over_h, s)
        grids = sorted({(x.n_in, x.n_theta) for x in ba.steps})
        form = "the 3/2 rule" if dealias else "collocated"
        print(f"({part}) the adaptive branch (n_theta <= 16, n_in <= 96, {form}): "
              f"{wall_a:.1f} s ({C.verdict(wall_a, TARGET_RESOLVED_SECONDS)} target "
              f"{TARGET_RESOLVED_SECONDS:.0f} s), steps converged "
              f"{sum(x.converged for x in ba.steps)}/{len(ba.steps)}, grids (n_in, n_theta) "
              f"{grids}; resolution check at d/h = {last.d_over_h:.4g}: {check.to_dict()}, "
              f"missed {[name for name, *_ in check.failed()]}")
        out["adaptive_branch" + ("_dealiased" if dealias else "")] = dict(
            seconds=wall_a, target_seconds=TARGET_RESOLVED_SECONDS, dealias=dealias,
            converged_steps=sum(x.converged for x in ba.steps), steps=len(ba.steps),
            grids=grids, check=check.to_dict(), F_tilde_last=last.F_tilde)
    C.write_json(NAME, out, args.out)


if __name__ == "__main__":
    main()
