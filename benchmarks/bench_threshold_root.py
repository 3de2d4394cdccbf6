"""Benchmark: one d_w(m) root for m = 7, and find_threshold(modes=[7], check=False).

    .venv/bin/python benchmarks/bench_threshold_root.py [--quick] [--repeat N] [--threads N]

The root of lambda_min(delta, 7) = 0 by each of the toolkit's own root finders,
on the bracket of the sweep's grid (the grid and the lambda_min values on it from
stability.modemap.mode_curve):

* method 'sweep': stability.threshold._root (Brent, xtol = 1e-10 d_lo) on that bracket;
* method 'newton': stability.neutral.neutral_delta (safeguarded Newton in delta with the
  exact lambda_delta) from the bracket's low end, a fresh base-state Family each call;

plus find_threshold(problem, modes=[7], check=False) end to end with both methods, all
with cProfile.  Target < 100 ms.
Writes benchmarks/results/bench_threshold_root.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys

import basestates as bs
from stability import Settings, find_threshold, lambda_min, modemap, neutral
from stability import threshold as T

NAME = "bench_threshold_root"
M = 7
#: the settings of the internals timed here: lambda_min and the roots (dense, xtol 1e-10)
SETTINGS = Settings.make(model=TH.MODEL, N=TH.N_OP, N_base=TH.N_BASE, backend="dense",
                         xtol=1e-10, modes=(M,))
#: the sweep's grid is searched up to here for the bracket of m = 7 (d_w/h = 16.84)
D_SEARCH = 40.0


def internal(name):
    """A private function of stability.threshold (the sweep's own grid and Brent root:
    calling it is not a copy, but its name or signature may move)."""
    fn = getattr(T, name, None)
    if fn is None:
        raise RuntimeError(f"stability.threshold.{name} is gone; update "
                           "benchmarks/bench_threshold_root.py")
    return fn


def bracket():
    """((state_lo, lam_lo), (state_hi, lam_hi)): the first sign change of lambda_min(., 7)
    on the sweep's grid (stability.threshold._grid with the default delta_lo, ratio)."""
    grid = internal("_grid")(SETTINGS.delta_lo, SETTINGS.delta_max, SETTINGS.ratio)
    deltas, states, lam = modemap.mode_curve(TH.PROBLEM, grid[grid <= D_SEARCH], SETTINGS)
    for i in range(1, len(deltas)):
        if lam[i - 1, 0] > 0 >= lam[i, 0]:
            return (states[i - 1], lam[i - 1, 0]), (states[i], lam[i, 0])
    raise RuntimeError(f"m = {M} stable up to d/h = {D_SEARCH:g}")


def measure(args):
    rep = args.repeat or (5 if args.quick else 10)
    rep_thr = max(3, rep // 2)
    br = bracket()
    (lo, _), (hi, _) = br
    root_fn = internal("_root")
    try:
        d_sweep, cache = root_fn(TH.PROBLEM, M, br, SETTINGS)
    except TypeError as exc:
        raise RuntimeError(f"stability.threshold._root changed its signature ({exc}); "
                           "update benchmarks/bench_threshold_root.py") from exc
    t_sweep = C.timeit(lambda: root_fn(TH.PROBLEM, M, br, SETTINGS), repeat=rep, warmup=1)
    total_s, rows_s = C.profile_rows(lambda: root_fn(TH.PROBLEM, M, br, SETTINGS))

    def newton_root():
        fam = neutral.Family(TH.PROBLEM, SETTINGS, TH.N_BASE, start=lo)
        return neutral.neutral_delta(fam, M, lo.delta, slope=False), fam
    nroot, fam = newton_root()
    t_newton = C.timeit(newton_root, repeat=rep, warmup=1)
    total_n, rows_n = C.profile_rows(newton_root)

    # one lambda_min evaluation inside a root: base-state Newton + eigen-solve
    st = bs.solve(TH.PROBLEM, d_sweep, N=TH.N_BASE, start=lo)
    t_bs = C.timeit(lambda: bs.solve(TH.PROBLEM, d_sweep, N=TH.N_BASE, start=lo), repeat=rep)
    t_lam = C.timeit(lambda: lambda_min(st, M, SETTINGS), repeat=rep)

    thr = {}
    for meth in TH.METHODS:
        r = find_threshold(TH.PROBLEM, modes=[M], check=False, method=meth)
        t = C.timeit(lambda: find_threshold(TH.PROBLEM, modes=[M], check=False, method=meth),
                     repeat=rep_thr, warmup=1)
        total, rows = C.profile_rows(
            lambda: find_threshold(TH.PROBLEM, modes=[M], check=False, method=meth))
        thr[meth] = dict(time=t, d_w=r.d_w_over_h, profile=C.top(total, rows),
                         parts=TH.profile_parts(rows),
                         verdict=C.verdict(1e3 * t["median"], TH.TARGETS["root_ms"]))
    target = TH.TARGETS["root_ms"]
    return {"b_root": dict(
        m=M, bracket=[lo.delta, hi.delta], N=TH.N_OP, N_base=TH.N_BASE,
        newton_iterations_at_root=st.iterations,
        time_one_newton_N_base=t_bs, time_one_lambda_N=t_lam,
        sweep_root=dict(d_w=d_sweep, evaluations=len(cache) - 2, time=t_sweep,
                        profile=C.top(total_s, rows_s), parts=TH.profile_parts(rows_s),
                        verdict=C.verdict(1e3 * t_sweep["median"], target)),
        newton_root=dict(d_w=nroot.delta, evaluations=len(fam.states) - 1, time=t_newton,
                         rel_diff_vs_sweep_root=abs(nroot.delta - d_sweep) / d_sweep,
                         profile=C.top(total_n, rows_n), parts=TH.profile_parts(rows_n),
                         verdict=C.verdict(1e3 * t_newton["median"], target)),
        threshold_modes7=thr, target_ms=target)}


def report(out):
    b = out["b_root"]
    s, n = b["sweep_root"], b["newton_root"]
    print(f"\n(b) one d_w(m) root, m = 7, bracket [{b['bracket'][0]:.4g}, {b['bracket'][1]:.4g}] "
          f"(N = {b['N']}, N_base = {b['N_base']}): d_w/h = {s['d_w']:.10g} (sweep), "
          f"newton differs by {n['rel_diff_vs_sweep_root']:.1e}")
    tgt = f"< {b['target_ms']:g} ms"
    rows = [(f"sweep root: threshold._root (Brent, {s['evaluations']} evaluations)",
             C.ms(s["time"]["median"]), tgt, s["verdict"]),
            (f"newton root: neutral.neutral_delta ({n['evaluations']} evaluations)",
             C.ms(n["time"]["median"]), tgt, n["verdict"])]
    for meth, v in b["threshold_modes7"].items():
        rows.append((f"find_threshold(modes=[7], check=False, method={meth!r})",
                     C.ms(v["time"]["median"]), tgt, v["verdict"]))
    rows += [(f"  one base-state Newton, N_base = {b['N_base']}",
              C.ms(b["time_one_newton_N_base"]["median"]), "", ""),
             (f"  one lambda_min, N = {b['N']}", C.ms(b["time_one_lambda_N"]["median"]), "", "")]
    print(C.table(rows, ["case", "median", "target", ""]))
    for label, parts in [("sweep root", s["parts"]), ("newton root", n["parts"])] + \
            [(f"find_threshold([7], {k})", v["parts"]) for k, v in b["threshold_modes7"].items()]:
        print(f"  where the time goes (cumulative, {label}):",
              ", ".join(f"{k} {1e3 * v:.1f} ms" for k, v in parts.items()))
    C.print_profile(s["profile"], "(b) profile of the sweep root (threshold._root)")
    C.print_profile(n["profile"], "(b) profile of the newton root (neutral.neutral_delta)")
    for meth, v in b["threshold_modes7"].items():
        C.print_profile(v["profile"], f"(b) profile of find_threshold(modes=[7], method={meth!r})")


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report))
