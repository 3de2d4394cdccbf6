"""Benchmark: the axisymmetric base state (basestates) against scipy's solve_bvp.

    .venv/bin/python benchmarks/bench_basestate.py [--quick] [--threads N]

(a) one Newton solve at N = 64 from a continuation neighbour (d/h 15.5 -> 16);
(b) the continuation d/h = 0.1 .. 40 (30 geometric points) at N = 64;
(c) the same with scipy.integrate.solve_bvp at matched accuracy, and the ratio;
plus the spectral convergence table |X(N) - X(160)| / X, |F(N) - F(160)| / F.
Writes benchmarks/results/bench_basestate.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported


import numpy as np

import basestates as bs
import _bvp

NAME = "bench_basestate"
PROBLEM = bs.Problem(nu=0.47, x0=0.3)
N = 64
N_REF = 160
PATH = np.geomspace(0.1, 40.0, 30)
CONV_N = (16, 24, 32, 48, 64, 96, 128)
CONV_DELTAS = (1.0, 16.0, 40.0)
#: solve_bvp tolerances tried, loosest first (it stops meeting them below ~1e-6:
#: the relative residual hits rounding and the mesh grows without bound)
TOLS = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7)
TARGETS = dict(newton_ms=20.0, continuation_s=1.0, bvp_ratio=50.0)


def rel(a, b):
    return abs(a - b) / abs(b)


def errors(X, F, ref):
    return dict(X=rel(X, ref.X), F=rel(F, ref.F))


def main():
    args = C.parser(__doc__.splitlines()[1]).parse_args()
    rep = args.repeat or (5 if args.quick else 30)
    rep_slow = args.repeat or (3 if args.quick else 9)
    env = C.environment()
    out = dict(environment=env, problem=dict(nu=PROBLEM.nu, x0=PROBLEM.x0, A="inf", tau=0.0,
                                           outer=PROBLEM.outer), targets=TARGETS)
    print(f"{NAME}: {env['cpus']} CPUs, BLAS threads {env['blas_threads']}, load "
          f"{env['loadavg']}, PETSc build: {env['petsc_build']}")

    # ---- reference N = 160 on every delta used below
    ref_deltas = sorted(set(PATH.tolist()) | {1.0, 15.5, 16.0})
    ref = {round(s.delta, 12): s for s in bs.branch(PROBLEM, ref_deltas, N=N_REF)}
    R = lambda d: ref[round(float(d), 12)]  # noqa: E731

    # ---- (a) one Newton solve from the neighbour
    s155 = bs.branch(PROBLEM, [15.5], N=N)[0]
    st16 = bs.solve(PROBLEM, 16.0, N=N, start=s155)
    ta = C.timeit(lambda: bs.solve(PROBLEM, 16.0, N=N, start=s155), repeat=rep, warmup=2)
    prof_a = C.profile_top(
        lambda: [bs.solve(PROBLEM, 16.0, N=N, start=s155) for _ in range(20)], 10, "tottime")
    e16 = errors(st16.X, st16.F, R(16.0))
    out["newton"] = dict(delta=16.0, from_delta=15.5, N=N, time=ta, iterations=st16.iterations,
                         X=st16.X, F=st16.F, tail=st16.tail, converged=st16.converged,
                         rel_error_vs_N160=e16, profile_x20=prof_a,
                         target_ms=TARGETS["newton_ms"],
                         verdict=C.verdict(1e3 * ta["median"], TARGETS["newton_ms"]))

    # ---- (b) continuation 0.1 .. 40
    states = bs.branch(PROBLEM, PATH, N=N)
    tb = C.timeit(lambda: bs.branch(PROBLEM, PATH, N=N), repeat=rep_slow)
    e_path = [errors(s.X, s.F, R(s.delta)) for s in states]
    unresolved = [s.delta for s in states if not s.converged]
    out["continuation"] = dict(
        deltas=PATH, N=N, time=tb, newton_solves=len(PATH) + 1,
        iterations=[s.iterations for s in states], tails=[s.tail for s in states],
        converged=[s.converged for s in states], unresolved_deltas=unresolved,
        rel_error_vs_N160=e_path, target_s=TARGETS["continuation_s"],
        verdict=C.verdict(tb["median"], TARGETS["continuation_s"]))
    # the same path at N = 96 (what the threshold code uses), for scale
    tb96 = C.timeit(lambda: bs.branch(PROBLEM, PATH, N=96), repeat=rep_slow)
    out["continuation"]["time_N96"] = tb96

    # ---- spectral convergence table
    conv = []
    for n in CONV_N:
        row = dict(N=n)
        try:
            sts = bs.branch(PROBLEM, CONV_DELTAS, N=n)
            for s in sts:
                r = R(s.delta)
                row[f"{s.delta:g}"] = dict(X=rel(s.X, r.X), F=rel(s.F, r.F), tail=s.tail,
                                           converged=s.converged)
        except Exception as exc:  # noqa: BLE001 - report, do not stop
            row["error"] = f"{type(exc).__name__}: {exc}"[:200]
        conv.append(row)
    out["convergence"] = dict(reference_N=N_REF, deltas=CONV_DELTAS, rows=conv)

    # ---- (c) solve_bvp at matched accuracy at d/h = 16
    target_err = e16
    search = []
    chosen = None
    for tol in TOLS:
        try:
            b155 = _bvp.continuation(PROBLEM, [15.5], tol)[0]
            b16 = _bvp.solve(PROBLEM, 16.0, b155, tol)
        except Exception as exc:  # noqa: BLE001
            search.append(dict(tol=tol, error=str(exc)[:200]))
            continue
        e = errors(b16.X, b16.F, R(16.0))
        ok = b16.success and e["X"] <= target_err["X"] and e["F"] <= target_err["F"]
        search.append(dict(tol=tol, status=b16.status, nodes=b16.nodes, seconds=b16.seconds,
                           rel_error_vs_N160=e, matched=ok))
        if ok:
            chosen = (tol, b155)
            break
    bvp = dict(target_rel_error=target_err, search=search)
    if chosen is None:
        bvp["note"] = "no tolerance in TOLS reached the spectral N = 64 accuracy"
        tol = search[-1]["tol"]
        b155 = _bvp.continuation(PROBLEM, [15.5], tol)[0]
    else:
        tol, b155 = chosen
    b16 = _bvp.solve(PROBLEM, 16.0, b155, tol)
    tc = C.timeit(lambda: _bvp.solve(PROBLEM, 16.0, b155, tol), repeat=rep, warmup=1)
    # the same without the exact Jacobians (solve_bvp's finite differences)
    tc_fd = C.timeit(lambda: _bvp.solve(PROBLEM, 16.0, b155, tol, jac=False),
                     repeat=max(3, rep // 3), warmup=1)
    # naive hand-on of the whole previous mesh (no thinning) from its own continuation
    b155_full = _bvp.continuation(PROBLEM, [15.5], tol, guess_nodes=None)[0]
    tc_full = C.timeit(lambda: _bvp.solve(PROBLEM, 16.0, b155_full, tol, guess_nodes=None),
                       repeat=max(3, rep // 3), warmup=1)
    bvp["single"] = dict(
        tol=tol, nodes=b16.nodes, guess_nodes=_bvp.GUESS_NODES, X=b16.X, F=b16.F,
        rel_error_vs_N160=errors(b16.X, b16.F, R(16.0)), time=tc,
        ratio_vs_spectral=tc["median"] / ta["median"],
        time_fd_jacobian=tc_fd, ratio_fd_jacobian=tc_fd["median"] / ta["median"],
        time_unthinned_guess=tc_full, nodes_unthinned=int(b155_full.nodes),
        ratio_unthinned_guess=tc_full["median"] / ta["median"],
        target_ratio=TARGETS["bvp_ratio"],
        verdict=C.verdict(tc["median"] / ta["median"], TARGETS["bvp_ratio"], "min"))

    # continuation 0.1 .. 40 with solve_bvp at the same tolerance
    bpath = _bvp.continuation(PROBLEM, PATH, tol)
    tcc = C.timeit(lambda: _bvp.continuation(PROBLEM, PATH, tol), repeat=rep_slow)
    eb = [errors(s.X, s.F, R(s.delta)) for s in bpath]
    matched = [b["X"] <= a["X"] and b["F"] <= a["F"] for a, b in zip(e_path, eb)]
    # tightest tolerance at which the bvp path still runs: how many points match then
    tight = []
    for t2 in TOLS[TOLS.index(tol) + 1:]:
        try:
            t0 = C.time.perf_counter()
            bp2 = _bvp.continuation(PROBLEM, PATH, t2)
            sec = C.time.perf_counter() - t0
            e2 = [errors(s.X, s.F, R(s.delta)) for s in bp2]
            m2 = [b["X"] <= a["X"] and b["F"] <= a["F"] for a, b in zip(e_path, e2)]
            tight.append(dict(tol=t2, seconds_once=sec, matched_points=int(sum(m2)),
                              max_nodes=max(s.nodes for s in bp2)))
        except Exception as exc:  # noqa: BLE001
            tight.append(dict(tol=t2, error=str(exc)[:160]))
            break
    bvp["continuation"] = dict(
        tol=tol, time=tcc, ratio_vs_spectral=tcc["median"] / tb["median"],
        ratio_vs_spectral_N96=tcc["median"] / tb96["median"],
        nodes=[s.nodes for s in bpath], rel_error_vs_N160=eb,
        matched_points=int(sum(matched)), points=len(PATH),
        matched_at_delta_ge_10=all(m for m, d in zip(matched, PATH) if d >= 10),
        tighter=tight)
    out["solve_bvp"] = bvp

    C.write_json(NAME, out, args.out)
    report(out)


def report(out):
    a, b, bv = out["newton"], out["continuation"], out["solve_bvp"]
    print("\n(a,b) spectral base state, Problem(nu=0.47, x0=0.3), N = 64")
    rows = [("Newton 15.5 -> 16 (" + str(a["iterations"]) + " it)", C.ms(a["time"]["median"]),
             C.ms(a["time"]["min"]), f"< {a['target_ms']:g} ms", a["verdict"]),
            ("continuation 0.1..40 (30 pts)", C.ms(b["time"]["median"]), C.ms(b["time"]["min"]),
             f"< {b['target_s']:g} s", b["verdict"]),
            ("  same at N = 96", C.ms(b["time_N96"]["median"]), C.ms(b["time_N96"]["min"]), "", "")]
    print(C.table(rows, ["case", "median", "min", "target", ""]))
    if b["unresolved_deltas"]:
        print("  N = 64 states flagged unresolved (tail > 1e-7): d/h = "
              + ", ".join(f"{d:.3g}" for d in b["unresolved_deltas"]))
    print(f"  rel. error of N = 64 at d/h = 16 vs N = 160: X {a['rel_error_vs_N160']['X']:.2e}, "
          f"F {a['rel_error_vs_N160']['F']:.2e}")
    C.print_profile(a["profile_x20"], "(a) profile of 20 Newton solves")

    print("\nspectral convergence |X(N)-X(160)|/X , |F(N)-F(160)|/F  (* = flagged unresolved)")
    rows = []
    for r in out["convergence"]["rows"]:
        if "error" in r:
            rows.append([r["N"]] + ["failed"] * 6)
            continue
        cells = [r["N"]]
        for d in out["convergence"]["deltas"]:
            c = r[f"{d:g}"]
            star = "" if c["converged"] else "*"
            cells += [f"{c['X']:.1e}{star}", f"{c['F']:.1e}{star}"]
        rows.append(cells)
    hdr = ["N"] + [f"{k} d/h={d:g}" for d in out["convergence"]["deltas"] for k in ("X", "F")]
    print(C.table(rows, hdr))

    s = bv["single"]
    print(f"\n(c) solve_bvp (tol = bc_tol = {s['tol']:g}, exact Jacobians, guess thinned to "
          f"{s['guess_nodes']} nodes) at matched accuracy")
    print("  tolerance search at d/h = 16 (target: X err <= "
          f"{bv['target_rel_error']['X']:.2e}, F err <= {bv['target_rel_error']['F']:.2e}):")
    print(C.table([(f"{r['tol']:g}", r.get("nodes", "-"),
                    f"{r['rel_error_vs_N160']['X']:.2e}" if "rel_error_vs_N160" in r else r.get("error", ""),
                    f"{r['rel_error_vs_N160']['F']:.2e}" if "rel_error_vs_N160" in r else "",
                    r.get("matched", "")) for r in bv["search"]],
                  ["tol", "nodes", "X err", "F err", "matched"]))
    c = bv["continuation"]
    rows = [("one solve 15.5 -> 16", C.ms(s["time"]["median"]), f"{s['ratio_vs_spectral']:.1f}x",
             f">= {s['target_ratio']:g}x", s["verdict"]),
            ("  finite-difference Jacobians", C.ms(s["time_fd_jacobian"]["median"]),
             f"{s['ratio_fd_jacobian']:.1f}x", "", ""),
            (f"  whole previous mesh as guess ({s['nodes_unthinned']} nodes)",
             C.ms(s["time_unthinned_guess"]["median"]), f"{s['ratio_unthinned_guess']:.1f}x", "", ""),
            ("continuation 0.1..40 (vs spectral N = 64)", C.ms(c["time"]["median"]),
             f"{c['ratio_vs_spectral']:.1f}x", "", ""),
            ("  the same vs spectral N = 96", "", f"{c['ratio_vs_spectral_N96']:.1f}x", "", "")]
    print(C.table(rows, ["solve_bvp case", "median", "bvp/spectral", "target", ""]))
    print(f"  continuation: solve_bvp at least as accurate as spectral N = 64 at "
          f"{c['matched_points']}/{c['points']} points (all d/h >= 10: "
          f"{c['matched_at_delta_ge_10']}); nodes {min(c['nodes'])}..{max(c['nodes'])}")
    for t in c["tighter"]:
        if "error" in t:
            print(f"  tol {t['tol']:g}: {t['error']}")
        else:
            print(f"  tol {t['tol']:g}: matched {t['matched_points']}/{c['points']} points, "
                  f"{t['seconds_once']:.2f} s once, up to {t['max_nodes']} nodes")


if __name__ == "__main__":
    main()
