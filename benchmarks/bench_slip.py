"""Benchmark: the cost of partial slip (issue 8).

A partial-slip threshold against the complete-slip one of the same problem,
measured in one run (target: at most 1.2x), on a sheet where the two differ
(a/l_g = 100, tau = 1: the sheet wrinkles before it slides everywhere) and on
the Fig. 2 sheet (complete slip at threshold: the partial branch only adds the
front solve while r* < a).  Both include the slip onset d*, which
find_threshold takes from the states of its own search on the partial
branch (a complete-slip problem has to continue the partial branch from the
plate for it).  Also d* alone, from the plate.  Timings are medians; nothing
is asserted: a missed target is printed MISSED.

Run: ``.venv/bin/python benchmarks/bench_slip.py [--quick]``; writes
``benchmarks/results/bench_slip.json``.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import basestates as bs
from basestates import Problem, Sheet
from stability import find_threshold

NAME = "bench_slip"
TARGET_RATIO = 1.2
CASES = {
    "a/l_g = 100, tau = 1 (partial at threshold)": Problem(nu=0.47, x0=0.3, A=100.0, tau=1.0),
    "Fig. 2 sheet, mu = 0.32 (complete at threshold)":
        Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=0.32).problem(),
}


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    rep = args.repeat or (2 if args.quick else 5)
    out = dict(env=C.environment(), target_ratio=TARGET_RATIO, cases={})
    print(f"{'case':50s} {'partial':>9s} {'complete':>9s} {'ratio':>6s}  d*/h     (s, median of {rep})")
    for name, p in CASES.items():
        tp = C.timeit(lambda: find_threshold(p), repeat=rep)
        tc = C.timeit(lambda: find_threshold(p.with_(slip="complete")), repeat=rep)
        td = C.timeit(lambda: bs.slip_onset(p), repeat=rep)
        ratio = tp["median"] / tc["median"]
        verdict = "met" if ratio <= TARGET_RATIO else "MISSED"
        out["cases"][name] = dict(partial=tp, complete=tc, slip_onset=td, ratio=ratio,
                                  verdict=verdict, d_star=bs.slip_onset(p))
        print(f"{name:50s} {tp['median']:9.3f} {tc['median']:9.3f} {ratio:6.2f}  "
              f"{out['cases'][name]['d_star']:.2f}  ({verdict}; d* itself {td['median']:.3f} s)")
    C.write_json(NAME, out, args.out)


if __name__ == "__main__":
    main()
