"""Benchmark: the nonlinear 2-D branch (issues 11, 17).

(a) the m = 7 branch of the Fig. 2 sheet, frictionless, from 0.8 d_w to
1.5 d_w (28 lifts) at the default settings (adaptive resolution from (64,
24, 6), the angular Galerkin form with the 3/2 rule): wall time against
issue 17's target of 2 minutes, steps converged, the grids, and the
resolution check (postbuckling.refine) at 1.5 d_w; (b) the convergence of
F, the amplitude and R_max at d = 1.3 d_w in n_in and n_theta on fixed
collocated grids (the study of docs/postbuckling.md section 5); (c) the
same branch on the fixed starting grid (the 3/2 rule), against issue 11's
target of 10 minutes; (d) the adaptive branch collocated (``dealias``
False).  Nothing is asserted: a missed target is printed MISSED.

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


def _adaptive(part, lifts, settings, label, out, key):
    t0 = time.perf_counter()
    b = follow(FIG2, 7, lifts, settings)
    wall = time.perf_counter() - t0
    last = b.steps[-1]
    t0 = time.perf_counter()
    check = resolution_check(b.grid(last), last.q, last.d_over_h, settings)
    t_check = time.perf_counter() - t0
    grids = sorted({(x.n_in, x.n_out, x.n_theta) for x in b.steps})
    done = sum(x.converged for x in b.steps)
    print(f"({part}) m = 7 branch 0.8-1.5 d_w, {len(lifts)} lifts, {label}: {wall:.1f} s "
          f"({C.verdict(wall, TARGET_RESOLVED_SECONDS)} target {TARGET_RESOLVED_SECONDS:.0f} s), "
          f"{len(b.path)} arclength points, steps converged {done}/{len(b.steps)}, "
          f"d_w/h {b.d_w_over_h:.5f}, grids {grids}, events {[e.to_dict() for e in b.events]}; "
          f"resolution check at d/h = {last.d_over_h:.4g} ({t_check:.1f} s): "
          f"{check.to_dict()}, missed {[name for name, *_ in check.failed()]}")
    out[key] = dict(seconds=wall, target_seconds=TARGET_RESOLVED_SECONDS,
                    dealias=settings.dealias, converged_steps=done, steps=len(b.steps),
                    path=len(b.path), d_w_over_h=b.d_w_over_h, grids=grids,
                    check=check.to_dict(), check_seconds=t_check,
                    branch=[x.to_dict() for x in b.steps])


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    d_w = find_threshold(FIG2).d_w_over_h
    lifts = np.linspace(0.8 * d_w, 1.5 * d_w, 28)
    out = dict(env=C.environment(), linear_d_w_over_h=d_w)
    if not args.quick:
        _adaptive("a", lifts, DEFAULTS, "default settings", out, "default_branch")
    rows, conv = [], []
    for n_in, n_theta in (RESOLUTIONS[:2] if args.quick else RESOLUTIONS):
        s = DEFAULTS.with_(n_in=n_in, n_theta=n_theta, dealias=False).fixed()
        t0 = time.perf_counter()
        st = follow(FIG2, 7, [1.1 * d_w, 1.3 * d_w], s).steps[-1]
        t = time.perf_counter() - t0
        rows.append([n_in, n_theta, f"{st.F_tilde:.6f}", f"{st.amplitude_over_h:.6f}",
                     f"{st.R_max_over_lg:.6f}", f"{t:.1f}"])
        conv.append(dict(n_in=n_in, n_theta=n_theta, F_tilde=st.F_tilde,
                         amplitude_over_h=st.amplitude_over_h, R_max=st.R_max_over_lg,
                         seconds=t))
    print(f"(b) convergence at d = 1.3 d_w = {1.3 * d_w:.4f} h (n_out = {DEFAULTS.n_out}, "
          "fixed collocated grids)")
    print(C.table(rows, ["n_in", "n_theta", "F~", "a/h", "R_max/l_g", "s"]))
    out["convergence"] = conv
    start = DEFAULTS.fixed() if not args.quick else DEFAULTS.with_(n_in=40).fixed()
    t0 = time.perf_counter()
    b = follow(FIG2, 7, lifts, start)
    wall = time.perf_counter() - t0
    print(f"(c) the same branch on the fixed starting grid ({start.n_in}, {start.n_out}, "
          f"{start.n_theta}): {wall:.1f} s ({C.verdict(wall, TARGET_SECONDS)} target "
          f"{TARGET_SECONDS:.0f} s), {len(b.path)} arclength points, steps converged "
          f"{sum(x.converged for x in b.steps)}/{len(b.steps)}")
    out["fixed_branch"] = dict(seconds=wall, target_seconds=TARGET_SECONDS, path=len(b.path),
                               converged_steps=sum(x.converged for x in b.steps),
                               steps=[x.to_dict() for x in b.steps])
    if not args.quick:
        _adaptive("d", lifts, DEFAULTS.with_(dealias=False), "adaptive, collocated", out,
                  "collocated_branch")
    C.write_json(NAME, out, args.out)


if __name__ == "__main__":
    main()
