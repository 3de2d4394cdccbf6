"""Benchmark: the Bloch-Floquet stability of wrinkled states (issue 19).

(a) one state of the 7-fold branch of the Fig. 2 sheet (frictionless,
d/h = 17): the cost of each block j = 0..3 split into the assembly
(postbuckling.bloch.block: the residual in forward-mode arithmetic) and the
eigenvalues (postbuckling.spectra.spectrum: shift-invert), against the
angular resolution n_theta = 4, 6, 8, 10 at n_in = 64, with the block's size;
(b) issue 19's target: the branch from 0.8 d_w to 2 d_w with every block at
every step (follow + postbuckling.secondary.along) in at most 10 minutes,
at the default grid (not the adapted one: states past ~1.1 d_w are not
resolved there, so this measures the cost, not a result), split between the
branch and the eigenproblems; (c) the states at d/h = 20, 22, 24 on the
finer grid (n_in, n_out, n_theta) = (80, 24, 16), their indicators and the
lowest eigenvalue of each block (docs/postbuckling.md section 7; about
20 min); (d) the first secondary instability of the 6-fold branch of a
smaller sheet, a/l_g = 20: every block at d/h = 16.4 and 16.9 on the grids
(80, 24, 12) and (80, 24, 16) (about 25 min).  Nothing is asserted: a missed
target is printed MISSED.

Run: ``.venv/bin/python benchmarks/bench_bloch.py [--quick]``; writes
``benchmarks/results/bench_bloch.json``.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time

import numpy as np

from postbuckling import DEFAULTS, follow
from postbuckling.bloch import block
from postbuckling.secondary import along
from postbuckling.spectra import spectrum, verdicts
from postbuckling.validate import FIG2
from stability import find_threshold

NAME = "bench_bloch"
TARGET_SECONDS = 600.0
N_THETA = (4, 6, 8, 10)
#: part (c): the finer grid and its lifts
FINE = dict(n_in=80, n_out=24, n_theta=16)
FINE_LIFTS = (20.0, 22.0, 24.0)
#: part (d): the sheet, its lifts and grids
SMALL = FIG2.with_(A=20.0)
SMALL_LIFTS = (16.4, 16.9)
SMALL_THETA = (12, 16)


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    out = dict(env=C.environment(), target_seconds=TARGET_SECONDS, blocks=[])
    rows = []
    for n_theta in (N_THETA[:2] if args.quick else N_THETA):
        s = DEFAULTS.with_(n_theta=n_theta)
        br = follow(FIG2, 7, [17.0], s)
        st = br.steps[-1]
        disc = br.grid(st)
        for j in range(4):
            t0 = time.perf_counter()
            b = block(disc, st.q, st.d_over_h, j)
            t1 = time.perf_counter()
            sp = spectrum(b, 6)
            t2 = time.perf_counter()
            rows.append([n_theta, j, b.J.shape[0], f"{t1 - t0:.2f}", f"{t2 - t1:.2f}",
                         f"{sp.values[0].real:+.5f}"])
            out["blocks"].append(dict(n_theta=n_theta, j=j, size=b.J.shape[0],
                                      assembly_seconds=t1 - t0, eigen_seconds=t2 - t1,
                                      lowest=float(sp.values[0].real)))
    print("(a) one block at d/h = 17, m = 7, n_in = 64, n_out = 24")
    print(C.table(rows, ["n_theta", "j", "unknowns", "assembly s", "eigenvalues s",
                        "lowest (block 0: the rotation)"]))
    d_w = find_threshold(FIG2).d_w_over_h
    lifts = np.linspace(0.8 * d_w, 2.0 * d_w, 6 if args.quick else 25)
    t0 = time.perf_counter()
    br = follow(FIG2, 7, lifts, DEFAULTS)
    t_branch = time.perf_counter() - t0
    t0 = time.perf_counter()
    bloch = along(br)
    t_bloch = time.perf_counter() - t0
    total = t_branch + t_bloch
    print(f"(b) m = 7, 0.8-2 d_w, {len(br.steps)} steps at the default grid: branch "
          f"{t_branch:.1f} s, Bloch blocks {t_bloch:.1f} s, total {total:.1f} s "
          f"({C.verdict(total, TARGET_SECONDS)} target {TARGET_SECONDS:.0f} s); converged "
          f"steps {sum(s.converged for s in br.steps)}/{len(br.steps)}; secondary "
          f"{[e.to_dict() for e in bloch.secondary]}")
    out["branch"] = dict(steps=len(br.steps), branch_seconds=t_branch, bloch_seconds=t_bloch,
                         converged_steps=sum(s.converged for s in br.steps),
                         secondary=[e.to_dict() for e in bloch.secondary],
                         bloch=bloch.to_dict())
    if not args.quick:
        t0 = time.perf_counter()
        fine = follow(FIG2, 7, FINE_LIFTS, DEFAULTS.with_(**FINE))
        t_fine = time.perf_counter() - t0
        out["fine"] = dict(grid=FINE, branch_seconds=t_fine, states=[])
        print(f"(c) the states on the grid {FINE} (branch {t_fine:.0f} s):")
        for s in fine.steps:
            t0 = time.perf_counter()
            v = verdicts(fine.grid(s), s.q, s.d_over_h)
            t_v = time.perf_counter() - t0
            print(f"  d/h = {s.d_over_h:g}: converged {s.converged} (energy gap "
                  f"{s.energy_gap:.1e}, angular tail {s.angular_tail:.1e}); lowest per block "
                  + ", ".join(f"{b.lowest:.4f} ({b.harmonic})" for b in v)
                  + f"; rotation {v[0].rotation:.1e}; {t_v:.0f} s")
            out["fine"]["states"].append(dict(d_over_h=s.d_over_h, converged=s.converged,
                                              energy_gap=s.energy_gap,
                                              angular_tail=s.angular_tail, seconds=t_v,
                                              blocks=[b.to_dict() for b in v]))
        out["small"] = []
        for n_theta in SMALL_THETA:
            grid = DEFAULTS.with_(n_in=80, n_theta=n_theta)
            small = follow(SMALL, 6, SMALL_LIFTS, grid)
            print(f"(d) a/l_g = 20, m = 6 on the grid (80, 24, {n_theta}):")
            for s in small.steps:
                v = verdicts(small.grid(s), s.q, s.d_over_h)
                print(f"  d/h = {s.d_over_h:g}: converged {s.converged} (energy gap "
                      f"{s.energy_gap:.1e}, angular tail {s.angular_tail:.1e}); lowest per "
                      "block " + ", ".join(f"{b.lowest:.5f} ({b.harmonic})" for b in v))
                out["small"].append(dict(n_theta=n_theta, d_over_h=s.d_over_h,
                                         converged=s.converged, energy_gap=s.energy_gap,
                                         angular_tail=s.angular_tail,
                                         blocks=[b.to_dict() for b in v]))
    C.write_json(NAME, out, args.out)


if __name__ == "__main__":
    main()
