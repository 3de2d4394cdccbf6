"""Benchmark: d_w(m*) with an independent base state (scipy's solve_bvp), at matched accuracy.

    .venv/bin/python benchmarks/bench_threshold_bvp.py [--quick] [--method newton|sweep]

The spectral threshold is find_threshold(problem, modes=range(3, 15), check=False)
(timed, ``--method``, default 'newton'); its error is taken against the
high-resolution spectral reference (N = 96, N_base = 160; quick: 64, 128).  The
independent check: base states from solve_bvp (benchmarks/_bvp.py, a collocation
method on its own mesh, nothing shared with basestates but the contact law),
sampled on N_base Chebyshev nodes into a stability.Profile (checked to reproduce the
BaseState path), then the toolkit's own operator and dense QZ (stability.smallest).
The solve_bvp tolerance is tightened until the base-state part of the d_w(m*) error
(the lambda difference at d_w over the exact lambda_delta of stability.neutral) is
below the spectral error of d_w(m*); at that tolerance d_w(m*) is rooted with the
solve_bvp base states on a narrow bracket around the spectral d_w.  Reported: both
errors, and the cost of one lambda_min evaluation by each route as a ratio measured
in the same run.

Not measured any more: the whole threshold "the classical way" (every mode bracketed
on a grid of solve_bvp states, then rooted), which needed a third copy of the sweep
inside the benchmark; see benchmarks/README.md.
Writes benchmarks/results/bench_threshold_bvp.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported
import _threshold as TH

import sys
import time

import numpy as np
from scipy.optimize import brentq

import basestates as bs
from stability import Profile, Settings, find_threshold, lambda_min, neutral, smallest
import _bvp

NAME = "bench_threshold_bvp"
#: solve_bvp tolerances tried, loosest first
TOLS = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7)
SETTINGS = Settings.make(model=TH.MODEL, N=TH.N_OP, N_base=TH.N_BASE, backend="dense")
#: the lift of the per-evaluation timing, relative to d_w (a neighbour's step in a root)
STEP = 1e-3


def bvp_lambda(st, m):
    """lambda_min about a solve_bvp state: sampled into a Profile, the toolkit's operator."""
    return smallest(_bvp.to_profile(st, TH.N_BASE), m, model=TH.MODEL, N=TH.N_OP).value


def bvp_root(m, dw, start, tol, width):
    """d_w(m) with solve_bvp base states: scipy's brentq on lambda_min(delta, m), each
    evaluation one solve_bvp run from ``start`` (the solve_bvp state at the spectral d_w).

    The only driver the independent route needs: one mode, one bracket [dw (1 - w),
    dw (1 + w)] widened by 10 until lambda changes sign (the spectral d_w is within
    ``width`` of the root), no grid, no mode search, no checks.
    """
    count = [0]

    def g(delta):
        count[0] += 1
        return bvp_lambda(_bvp.solve(TH.PROBLEM, delta, start, tol), m)
    w = width
    for _ in range(6):
        a, b = dw * (1 - w), dw * (1 + w)
        if g(a) > 0 >= g(b):
            root = brentq(g, a, b, xtol=SETTINGS.xtol * a, rtol=4 * np.finfo(float).eps,
                          maxiter=100)
            return root, count[0], [a, b]
        w *= 10
    raise RuntimeError(f"no sign change of the solve_bvp lambda_min({m}) within "
                       f"{w / 10:g} of d_w = {dw:g}")


def measure(args):
    rep = args.repeat or (3 if args.quick else 5)
    rep_eval = args.repeat or (3 if args.quick else 9)
    meth = args.method
    P = TH.PROBLEM

    def spectral():
        return find_threshold(P, modes=TH.MODES, check=False, method=meth)
    spec = spectral()
    t_spec = C.timeit(spectral, repeat=rep, warmup=0)
    ref = TH.reference(args.quick)
    m, dw = spec.m, spec.d_w_over_h
    ref_dw = ref["modes_d_w"][m]
    budget = abs(dw - ref_dw) / ref_dw            # the spectral error of d_w(m*)

    # sanity: the Profile path reproduces the BaseState path (d/h = 16, lambda ~ 0.09)
    st16 = bs.solve(P, 16.0, N=TH.N_BASE, start=spec.base_state)
    L = st16.lifted(st16.x)
    prof = Profile(x=st16.x, sigma_rr=L["sigma_rr"], sigma_tt=L["sigma_tt"], slope=L["slope"],
                   curvature=L["curvature"], nu=P.nu)
    lam16_state = smallest(st16, m, model=TH.MODEL, N=TH.N_OP).value
    lam16_prof = smallest(prof, m, model=TH.MODEL, N=TH.N_OP).value

    # lambda and its exact d lambda / d delta at the spectral d_w (stability.neutral)
    st_dw = bs.solve(P, dw, N=TH.N_BASE, start=spec.base_state)
    e = neutral.evaluate(neutral.Family(P, SETTINGS, TH.N_BASE, start=st_dw), dw, m, ("delta",))
    lam_state, slope = e.lam, e.lam_delta

    # tolerance search: the base-state part of the d_w error within the spectral error
    search, tol, b_dw, implied_at = [], None, None, None
    for t in TOLS:
        try:
            b = _bvp.continuation(P, [dw], t)[0]
            lam_b = bvp_lambda(b, m)
        except Exception as exc:  # noqa: BLE001
            search.append(dict(tol=t, error=str(exc)[:160]))
            continue
        implied = abs(lam_b - lam_state) / abs(slope) / dw
        ok = implied <= budget
        search.append(dict(tol=t, nodes=b.nodes, implied_rel_dw_error=implied, matched=ok))
        tol, b_dw, implied_at = t, b, implied
        if ok:
            break
    matched = bool(search and search[-1].get("matched"))
    if b_dw is None:
        raise RuntimeError("solve_bvp failed at every tolerance tried: " + repr(search))

    # d_w(m*) with the solve_bvp base states (timed once: it is slow)
    t0 = time.perf_counter()
    bvp_dw, evals, bracket = bvp_root(m, dw, b_dw, tol, max(4 * implied_at, 1e-7))
    t_root = time.perf_counter() - t0

    # one lambda_min evaluation near d_w, each route from its own state at d_w
    d1 = dw * (1 + STEP)
    t_eval_bvp = C.timeit(lambda: bvp_lambda(_bvp.solve(P, d1, b_dw, tol), m),
                          repeat=rep_eval, warmup=1)
    t_eval_spec = C.timeit(lambda: lambda_min(bs.solve(P, d1, N=TH.N_BASE, start=st_dw), m,
                                              SETTINGS), repeat=rep_eval, warmup=1)
    t_base_bvp = C.timeit(lambda: _bvp.solve(P, d1, b_dw, tol), repeat=rep_eval, warmup=0)
    t_base_spec = C.timeit(lambda: bs.solve(P, d1, N=TH.N_BASE, start=st_dw),
                           repeat=rep_eval, warmup=0)
    bvp_err = abs(bvp_dw - ref_dw) / ref_dw
    ratio = t_eval_bvp["median"] / t_eval_spec["median"]
    return {"e_bvp_reference": dict(
        reference=ref,
        spectral=dict(method=meth, N=TH.N_OP, N_base=TH.N_BASE, m=m, d_w=dw,
                      rel_error_m_star=budget, time=t_spec),
        profile_path_check=dict(delta=16.0, lambda_state=lam16_state, lambda_profile=lam16_prof,
                                rel_diff=abs(lam16_prof - lam16_state) / abs(lam16_state)),
        lambda_at_d_w=lam_state, dlambda_ddelta=slope, tol_search=search,
        bvp=dict(tol=tol, matched=matched, nodes_at_d_w=b_dw.nodes, d_w=bvp_dw,
                 bracket=bracket, evaluations=evals, seconds_root=t_root,
                 rel_error_m_star=bvp_err,
                 rel_diff_vs_spectral=abs(bvp_dw - dw) / dw,
                 within_2x_spectral_error=bvp_err <= 2.0 * budget),
        per_evaluation=dict(delta=d1, bvp=t_eval_bvp, spectral=t_eval_spec,
                            base_state_bvp=t_base_bvp, base_state_spectral=t_base_spec,
                            ratio=ratio,
                            ratio_base_state=t_base_bvp["median"] / t_base_spec["median"]))}


def report(out):
    e = out["e_bvp_reference"]
    r, s, b, pe = e["reference"], e["spectral"], e["bvp"], e["per_evaluation"]
    print("\n(e) d_w(m*) with solve_bvp base states (toolkit operator and dense QZ)")
    print(f"  reference: spectral N = {r['N']}, N_base = {r['N_base']}: m* = {r['m']}, "
          f"d_w/h = {r['d_w']:.10g}")
    print(f"  Profile path check at d/h = 16: |lambda(Profile) - lambda(BaseState)|/lambda = "
          f"{e['profile_path_check']['rel_diff']:.1e}")
    print(C.table([(f"{q['tol']:g}", q.get("nodes", "-"),
                    f"{q['implied_rel_dw_error']:.1e}" if "implied_rel_dw_error" in q
                    else q.get("error"), q.get("matched", "")) for q in e["tol_search"]],
                  ["tol", "nodes", "implied d_w err", "matched"]))
    if not b["matched"]:
        print(f"  no tolerance matched: the last that ran ({b['tol']:g}) is used")
    rows = [(f"find_threshold(method={s['method']!r}), m = 3..14", C.ms(s["time"]["median"]),
             s["m"], f"{s['d_w']:.10g}", f"{s['rel_error_m_star']:.1e}"),
            (f"solve_bvp (tol {b['tol']:g}) + QZ, d_w(m*) only, {b['evaluations']} evaluations",
             C.ms(b["seconds_root"]), s["m"], f"{b['d_w']:.10g}", f"{b['rel_error_m_star']:.1e}")]
    print(C.table(rows, ["route", "time", "m*", "d_w/h", "rel err d_w(m*)"]))
    print(f"  solve_bvp d_w(m*) - spectral d_w(m*): {b['rel_diff_vs_spectral']:.1e} relative")
    rows = [("one lambda_min(d, m*): base state + operator + QZ", C.ms(pe["spectral"]["median"]),
             C.ms(pe["bvp"]["median"]), f"{pe['ratio']:.1f}x"),
            ("  the base state alone", C.ms(pe["base_state_spectral"]["median"]),
             C.ms(pe["base_state_bvp"]["median"]), f"{pe['ratio_base_state']:.1f}x")]
    print(C.table(rows, ["near d_w (same run)", "spectral", "solve_bvp", "ratio"]))


if __name__ == "__main__":
    sys.exit(TH.run(NAME, __doc__, measure, report, add_args=TH.add_method))
