"""Benchmark: eigen-solves and the wrinkling threshold (stability).

    .venv/bin/python benchmarks/bench_threshold.py [--quick] [--threads N] [--skip-bvp]

(a) one eigen-solve at N = 64, dense, coupled model, m = 7 (assembly vs QZ);
(b) one d_w(m) root for m = 7 (Brent on lambda_min) and find_threshold(modes=[7]);
(c) the frictionless threshold over m = 3..14, check=False and check=True;
(d) SLEPc against dense (and ARPACK) as N grows, on the reduced pencil (lhs, rhs)
    and on the unreduced sparse pencil (K, M);
(e) the threshold the classical way: solve_bvp base states + dense QZ on the
    same operator, at matched accuracy, as a ratio measured in the same run;
(f) find_threshold() with other public settings (N_base, xtol, ratio, N): time and error;
(g) method='newton' against method='sweep' in the same run, checks on: the frictionless
    threshold and the Fig. 2 sheet (mold_star_15, h = 0.27 mm, a = 104 mm, r_ind = 1 mm,
    mu = 0.32); targets <= 0.12 s and >= 5x the sweep (issue 9).
Writes benchmarks/results/bench_threshold.json.  No timing is asserted.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.optimize import brentq

import basestates as bs
from stability import eigen
from stability import threshold as T
from stability.operator import assemble
from stability.settings import Settings
from stability.spectrum import smallest
import _bvp

NAME = "bench_threshold"
PROBLEM = bs.Problem(nu=0.47, x0=0.3)
MODES = tuple(range(3, 15))
MODEL = "coupled"
N_OP, N_BASE = 48, 96            # find_threshold() defaults
#: the settings of the internals timed in (b): lambda_min, _root (dense, xtol 1e-10)
SETTINGS_B = Settings.make(model=MODEL, N=N_OP, N_base=N_BASE, backend="dense", xtol=1e-10)
SCALING_N = (32, 64, 128, 256, 384)
TOLS = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7)
TARGETS = dict(eig_ms=10.0, root_ms=100.0, threshold_s=0.5, bvp_ratio=100.0,
               newton_s=0.12, newton_ratio=5.0)


def split_eig(P):
    """Time the pieces of spectrum.smallest: assembly is timed by the caller."""
    return eigen.solve(P.lhs, P.rhs, backend="dense")


def profile_parts(prof_rows_all):
    """Cumulative time of the package's main stages from a full cProfile row list."""
    keys = {"base-state Newton": "basestates/lifted.py", "assemble": "stability/operator.py",
            "eigen.solve": "stability/eigen.py"}
    names = {"base-state Newton": "(newton)", "assemble": "(assemble)",
             "eigen.solve": "(solve)"}
    out = {}
    for label, f in keys.items():
        rows = [r for r in prof_rows_all if f in r["function"] and r["function"].endswith(names[label])]
        out[label] = sum(r["cumtime"] for r in rows)
    return out


def full_profile(fn):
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
        short = fname.replace(str(C.ROOT) + "/", "")
        short = C.re.sub(r".*site-packages/", "", short)
        rows.append(dict(function=f"{short}:{line}({name})", ncalls=nc, tottime=tt, cumtime=ct))
    return st.total_tt, rows


def top(total, rows, n=10, key="tottime"):
    return dict(total=total, sort=key, top=sorted(rows, key=lambda r: -r[key])[:n])


# ---------------------------------------------------------------- (a)
def part_a(state, rep):
    m, N = 7, 64
    t_all = C.timeit(lambda: smallest(state, m, model=MODEL, N=N), repeat=rep, warmup=2)
    t_asm = C.timeit(lambda: assemble(state, m, model=MODEL, N=N), repeat=rep, warmup=1)
    P = assemble(state, m, model=MODEL, N=N)
    t_qz = C.timeit(lambda: eigen.solve(P.lhs, P.rhs, backend="dense"), repeat=rep, warmup=1)
    t_qz_vals = C.timeit(lambda: sla.eig(P.lhs, P.rhs, right=False), repeat=rep, warmup=1)
    t_std = C.timeit(lambda: sla.eigvals(np.linalg.solve(P.rhs, P.lhs)), repeat=rep, warmup=1)
    pair = smallest(state, m, model=MODEL, N=N)
    total, rows = full_profile(lambda: [smallest(state, m, model=MODEL, N=N) for _ in range(20)])
    return dict(m=m, N=N, model=MODEL, delta=state.delta, N_base=state.N,
                lambda_min=pair.value, rejected=pair.rejected, size=P.lhs.shape[0],
                time_smallest=t_all, time_assemble=t_asm, time_qz_with_vectors=t_qz,
                time_qz_values_only=t_qz_vals, time_standard_eig_B_inv_A=t_std,
                time_rest=t_all["median"] - t_asm["median"] - t_qz["median"],
                profile_x20=top(total, rows), target_ms=TARGETS["eig_ms"],
                verdict=C.verdict(1e3 * t_all["median"], TARGETS["eig_ms"]))


# ---------------------------------------------------------------- (b)
def bracket_for(m):
    """The grid bracket of find_threshold() for mode m alone: ((lo, lam_lo), (hi, lam_hi))."""
    grid = T._grid(2.0, 60.0, 1.15)
    prev = bs.branch(PROBLEM, [grid[0]], N=N_BASE)[0]
    lam_prev = T.lambda_min(prev, m, SETTINGS_B)
    for d in grid[1:]:
        st = bs.solve(PROBLEM, d, N=N_BASE, start=prev)
        lam = T.lambda_min(st, m, SETTINGS_B)
        if lam <= 0:
            return (prev, lam_prev), (st, lam)
        prev, lam_prev = st, lam
    raise RuntimeError(f"m = {m} stable up to {grid[-1]}")


def part_b(rep):
    m = 7
    bracket = bracket_for(m)
    (lo, _), (hi, _) = bracket
    a, b = lo.delta, hi.delta
    args = (PROBLEM, m, bracket, SETTINGS_B)
    try:
        root, cache = T._root(*args)
    except TypeError as exc:   # stability.threshold._root is internal: its signature may move
        raise RuntimeError(f"stability.threshold._root changed its signature ({exc}); "
                           "update part_b of benchmarks/bench_threshold.py") from exc
    t_root = C.timeit(lambda: T._root(*args), repeat=rep, warmup=1)
    total, rows = full_profile(lambda: T._root(*args))
    t_thr = C.timeit(lambda: T.find_threshold(PROBLEM, modes=[m], check=False),
                     repeat=max(3, rep // 2), warmup=1)
    total2, rows2 = full_profile(lambda: T.find_threshold(PROBLEM, modes=[m], check=False))
    # one lambda_min evaluation inside the root: base-state Newton + eigen-solve
    st = bs.solve(PROBLEM, root, N=N_BASE, start=lo)
    t_newton = C.timeit(lambda: bs.solve(PROBLEM, root, N=N_BASE, start=lo), repeat=rep)
    t_lam = C.timeit(lambda: T.lambda_min(st, m, SETTINGS_B), repeat=rep)
    return dict(m=m, bracket=[a, b], d_w=root, evaluations=len(cache) - 2, N=N_OP, N_base=N_BASE,
                newton_iterations_at_root=st.iterations,
                time_root=t_root, time_one_newton_N96=t_newton, time_one_lambda_N48=t_lam,
                profile_root=top(total, rows), parts_root=profile_parts(rows),
                time_threshold_modes7=t_thr, profile_threshold_modes7=top(total2, rows2),
                parts_threshold_modes7=profile_parts(rows2),
                target_ms=TARGETS["root_ms"],
                verdict_root=C.verdict(1e3 * t_root["median"], TARGETS["root_ms"]),
                verdict_threshold_modes7=C.verdict(1e3 * t_thr["median"], TARGETS["root_ms"]))


# ---------------------------------------------------------------- (c)
def part_c(rep):
    r0 = T.find_threshold(PROBLEM, modes=MODES, check=False)
    t0 = C.timeit(lambda: T.find_threshold(PROBLEM, modes=MODES, check=False), repeat=rep, warmup=0)
    r1 = T.find_threshold(PROBLEM, modes=MODES, check=True)
    t1 = C.timeit(lambda: T.find_threshold(PROBLEM, modes=MODES, check=True), repeat=rep, warmup=0)
    backends = {}
    for be in ("sparse", "slepc"):
        if be == "slepc" and not eigen.slepc_available():
            backends[be] = "skipped: SLEPc not installed"
            continue
        rb = T.find_threshold(PROBLEM, modes=MODES, check=False, backend=be)
        tb = C.timeit(lambda: T.find_threshold(PROBLEM, modes=MODES, check=False, backend=be),
                      repeat=rep, warmup=0)
        backends[be] = dict(time=tb, m=rb.m, d_w=rb.d_w_over_h,
                            rel_diff_vs_dense=abs(rb.d_w_over_h - r0.d_w_over_h) / r0.d_w_over_h)
    total, rows = full_profile(lambda: T.find_threshold(PROBLEM, modes=MODES, check=False))
    ncalls = {k: sum(r["ncalls"] for r in rows if r["function"].endswith(k))
              for k in ("(newton)", "(assemble)", "(_dense)")}
    return dict(modes=list(MODES), result=r1.to_dict(), m=r0.m, d_w=r0.d_w_over_h,
                modes_d_w={t.m: t.d_w_over_h for t in r0.modes},
                time_check_false=t0, time_check_true=t1, check_false_other_backends=backends,
                profile=top(total, rows), profile_cumulative=top(total, rows, key="cumtime"),
                parts=profile_parts(rows), calls=ncalls, target_s=TARGETS["threshold_s"],
                verdict_check_false=C.verdict(t0["median"], TARGETS["threshold_s"]),
                verdict_check_true=C.verdict(t1["median"], TARGETS["threshold_s"])), r0


# ---------------------------------------------------------------- (d)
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


def part_d(state, quick):
    have_slepc = eigen.slepc_available()
    rows = []
    # converged reference for the accuracy columns: dense QZ on the reduced pencil at N = 64
    lam_ref = smallest(state, 7, model=MODEL, N=64).value
    Ns = SCALING_N[:3] if quick else SCALING_N
    for N in Ns:
        reps = 7 if N <= 64 else (3 if N <= 128 else 1)
        if quick:
            reps = min(reps, 2)
        row = dict(N=N, repeat=reps)
        row["time_assemble"] = C.timeit(lambda: assemble(state, 7, model=MODEL, N=N),
                                        repeat=reps, warmup=0)["median"]
        P = assemble(state, 7, model=MODEL, N=N, full=True)
        K, M = P.full
        row["size_reduced"], row["size_full"] = P.lhs.shape[0], K.shape[0]
        row["nnz_full_fraction"] = float(np.count_nonzero(K)) / K.size
        ref = smallest(state, 7, model=MODEL, N=N)
        row["lambda_min_dense"] = ref.value
        row["time_smallest_dense"] = C.timeit(lambda: smallest(state, 7, model=MODEL, N=N),
                                              repeat=reps, warmup=0)["median"]
        cases = [("reduced_dense", "dense", P.lhs, P.rhs, None),
                 ("reduced_sparse", "sparse", P.lhs, P.rhs, None),
                 ("reduced_slepc", "slepc", P.lhs, P.rhs, None), ("full_dense", "dense", K, M, None),
                 ("full_sparse", "sparse", K, M, None)]
        for key, (opts, diag) in SLEPC_VARIANTS.items():
            cases.append((key, "slepc", sp.csr_matrix(K) if diag else K,
                          sp.csr_matrix(M) if diag else M, opts))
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
    return dict(m=7, model=MODEL, delta=state.delta, k=8, target=0.0, slepc=have_slepc,
                lambda_ref_N64=lam_ref, rows=rows,
                slepc_variants={k: dict(options=v[0], scipy_sparse_input=v[1])
                                for k, v in SLEPC_VARIANTS.items()},
                note=None if have_slepc else "skipped: SLEPc not installed (slepc4py/petsc4py "
                "not importable); dense and ARPACK columns measured")


# ---------------------------------------------------------------- (e)
def bvp_lambda(st, m, N=N_OP, nprof=N_BASE):
    return smallest(_bvp.to_profile(st, nprof), m, model=MODEL, N=N).value


def bvp_threshold(problem, modes, tol, N=N_OP, delta_lo=2.0, delta_max=60.0, ratio=1.15,
                  xtol=1e-10, span=2.0):
    """find_threshold() re-done with solve_bvp base states (same grid, same Brent)."""
    first = _bvp.continuation(problem, [delta_lo], tol)[0]
    if any(bvp_lambda(first, m, N) <= 0 for m in modes):
        raise ValueError("unstable at delta_lo")
    grid = T._grid(delta_lo, delta_max, ratio)
    pending, prev, brackets = set(modes), first, {}
    solves = 1
    for d in grid[1:]:
        if not pending or (brackets and d > span * min(b for _, _, b in brackets.values())):
            break
        st = _bvp.solve(problem, d, prev, tol)
        solves += 1
        for m in list(pending):
            if bvp_lambda(st, m, N) <= 0:
                brackets[m] = (prev, prev.delta, d)
                pending.discard(m)
        prev = st
    roots = {}
    for m, (lo, a, b) in sorted(brackets.items()):
        def g(delta, lo=lo, m=m):
            nonlocal solves
            solves += 1
            return bvp_lambda(_bvp.solve(problem, delta, lo, tol), m, N)
        roots[m] = brentq(g, a, b, xtol=xtol * a, rtol=4 * np.finfo(float).eps, maxiter=100)
    m_star = min(roots, key=roots.get)
    return dict(m=m_star, d_w=roots[m_star], modes_d_w=roots, solves=solves)


def part_e(spec_result, t_spec_check_false, quick):
    # reference: the spectral threshold at high resolution
    t0 = time.perf_counter()
    Nr, Nbr = (64, 128) if quick else (96, 160)
    ref = T.find_threshold(PROBLEM, modes=MODES, N=Nr, N_base=Nbr, check=False)
    t_ref = time.perf_counter() - t0
    ref_d = {t.m: t.d_w_over_h for t in ref.modes}
    spec_d = {t.m: t.d_w_over_h for t in spec_result.modes}
    spec_err = {m: abs(spec_d[m] - ref_d[m]) / ref_d[m] for m in ref_d if ref_d[m] and spec_d[m]}
    # accuracy budget: the spectral error of d_w(m*) itself (stricter than the max over m)
    budget = spec_err[spec_result.m]

    # sanity: the Profile path reproduces the BaseState path (at d/h = 16, lambda ~ 0.09)
    m = spec_result.m
    dw = spec_result.d_w_over_h
    st_dw = bs.solve(PROBLEM, dw, N=N_BASE, start=spec_result.base_state)
    from stability import Profile
    st16 = bs.solve(PROBLEM, 16.0, N=N_BASE, start=spec_result.base_state)
    L = st16.lifted(st16.x)
    prof = Profile(x=st16.x, sigma_rr=L["sigma_rr"], sigma_tt=L["sigma_tt"], slope=L["slope"],
                   curvature=L["curvature"], nu=PROBLEM.nu)
    lam16_state = smallest(st16, m, model=MODEL, N=N_OP).value
    lam16_prof = smallest(prof, m, model=MODEL, N=N_OP).value
    lam_state = smallest(st_dw, m, model=MODEL, N=N_OP).value
    # d lambda / d delta at the threshold (to turn a lambda error into a d_w error)
    h = 1e-3 * dw
    lam_p = smallest(bs.solve(PROBLEM, dw + h, N=N_BASE, start=st_dw), m, model=MODEL,
                     N=N_OP).value
    lam_m = smallest(bs.solve(PROBLEM, dw - h, N=N_BASE, start=st_dw), m, model=MODEL,
                     N=N_OP).value
    slope = (lam_p - lam_m) / (2 * h)

    # tolerance search: the base-state part of the d_w error must stay within the
    # spectral total error budget
    search, tol = [], None
    for t in TOLS:
        try:
            b = _bvp.continuation(PROBLEM, [dw], t)[0]
            lam_b = bvp_lambda(b, m)
        except Exception as exc:  # noqa: BLE001
            search.append(dict(tol=t, error=str(exc)[:160]))
            continue
        implied = abs(lam_b - lam_state) / abs(slope) / dw
        ok = implied <= budget
        search.append(dict(tol=t, nodes=b.nodes, implied_rel_dw_error=implied, matched=ok))
        if ok:
            tol = t
            break
    if tol is None:
        tol = TOLS[-1]

    # the reference threshold the classical way, timed, and the spectral one again
    t_b = time.perf_counter()
    res = bvp_threshold(PROBLEM, MODES, tol)
    t_bvp = time.perf_counter() - t_b
    t_s = C.timeit(lambda: T.find_threshold(PROBLEM, modes=MODES, check=False), repeat=3, warmup=0)
    bvp_err = {m2: abs(res["modes_d_w"][m2] - ref_d[m2]) / ref_d[m2]
               for m2 in res["modes_d_w"] if ref_d.get(m2)}
    base_part = {m2: abs(res["modes_d_w"][m2] - spec_d[m2]) / spec_d[m2]
                 for m2 in res["modes_d_w"] if spec_d.get(m2)}
    ratio = t_bvp / t_s["median"]
    return dict(
        reference=dict(N=Nr, N_base=Nbr, m=ref.m, d_w=ref.d_w_over_h, modes_d_w=ref_d,
                       seconds=t_ref),
        spectral=dict(N=N_OP, N_base=N_BASE, m=spec_result.m, d_w=spec_result.d_w_over_h,
                      rel_error_vs_reference=spec_err, max_rel_error=max(spec_err.values()),
                      rel_error_m_star=budget,
                      time_same_run=t_s, time_from_part_c=t_spec_check_false),
        profile_path_check=dict(delta=16.0, lambda_state=lam16_state, lambda_profile=lam16_prof,
                                rel_diff=abs(lam16_prof - lam16_state) / abs(lam16_state)),
        dlambda_ddelta=slope, tol_search=search,
        bvp=dict(tol=tol, m=res["m"], d_w=res["d_w"], modes_d_w=res["modes_d_w"],
                 base_state_solves=res["solves"], seconds=t_bvp,
                 rel_error_vs_reference=bvp_err, max_rel_error=max(bvp_err.values()),
                 rel_error_m_star=bvp_err.get(spec_result.m),
                 matched_m_star=bvp_err.get(spec_result.m, 1.0) <= 2.0 * budget,
                 modes_at_least_as_accurate=int(sum(bvp_err[k] <= spec_err.get(k, 0.0)
                                                    for k in bvp_err)),
                 rel_diff_vs_spectral_same_operator=base_part,
                 same_m_star=res["m"] == spec_result.m),
        ratio=ratio, target_ratio=TARGETS["bvp_ratio"],
        verdict=C.verdict(ratio, TARGETS["bvp_ratio"], "min"))


# ---------------------------------------------------------------- (f)
#: find_threshold() settings tried (its public parameters only): do they reach 0.5 s?
SETTINGS = ({}, dict(N_base=64), dict(N_base=80), dict(xtol=1e-8), dict(ratio=1.3),
            dict(N_base=80, xtol=1e-8, ratio=1.3), dict(N_base=80, xtol=1e-8, ratio=1.3, N=40))


def part_f(ref_d_w, rep):
    rows = []
    for kw in SETTINGS:
        row = dict(settings=kw)
        try:
            r = T.find_threshold(PROBLEM, modes=MODES, check=False, **kw)
            t = C.timeit(lambda: T.find_threshold(PROBLEM, modes=MODES, check=False, **kw),
                         repeat=rep, warmup=0)
            row.update(time=t, m=r.m, d_w=r.d_w_over_h,
                       rel_error_vs_reference=abs(r.d_w_over_h - ref_d_w) / ref_d_w)
        except Exception as exc:  # noqa: BLE001
            row["error"] = f"{type(exc).__name__}: {str(exc)[:160]}"
        rows.append(row)
    return dict(reference_d_w=ref_d_w, rows=rows, target_s=TARGETS["threshold_s"])


# ---------------------------------------------------------------- (g)
def part_g(rep):
    """Newton on the neutral curve against the sweep, both with the 3N/2 checks."""
    sheet = bs.Sheet.from_material("mold_star_15", h=0.27e-3, a=0.104, r_ind=1e-3, mu=0.32)
    cases = {"frictionless, a/l_g = inf, nu = 0.47, x0 = 0.3": PROBLEM,
             "Fig. 2 sheet, mu = 0.32": sheet.problem()}
    out = {}
    for name, prob in cases.items():
        row = {}
        for meth in ("newton", "sweep"):
            r = T.find_threshold(prob, modes=MODES, method=meth)
            t = C.timeit(lambda: T.find_threshold(prob, modes=MODES, method=meth),
                         repeat=rep if meth == "newton" else max(3, rep // 3), warmup=0)
            row[meth] = dict(time=t, m=r.m, d_w=r.d_w_over_h, m_c=r.m_continuous,
                             converged=r.converged)
        row["ratio"] = row["sweep"]["time"]["median"] / row["newton"]["time"]["median"]
        row["rel_diff_d_w"] = abs(row["newton"]["d_w"] / row["sweep"]["d_w"] - 1)
        row["verdict_time"] = C.verdict(row["newton"]["time"]["median"], TARGETS["newton_s"])
        row["verdict_ratio"] = C.verdict(row["ratio"], TARGETS["newton_ratio"], "min")
        out[name] = row
    return dict(modes=list(MODES), cases=out, target_s=TARGETS["newton_s"],
                target_ratio=TARGETS["newton_ratio"])


def main():
    p = C.parser(__doc__.splitlines()[1])
    p.add_argument("--skip-bvp", action="store_true", help="skip part (e)")
    p.add_argument("--only", default="abcdefg", help="parts to run, e.g. 'g'")
    args = p.parse_args()
    rep = args.repeat or (5 if args.quick else 30)
    rep_c = args.repeat or (2 if args.quick else 5)
    env = C.environment()
    print(f"{NAME}: {env['cpus']} CPUs, BLAS threads {env['blas_threads']}, load "
          f"{env['loadavg']}, PETSc build: {env['petsc_build']}, SLEPc: {env['slepc']}",
          flush=True)
    out = dict(environment=env, problem=dict(nu=PROBLEM.nu, x0=PROBLEM.x0, A="inf", tau=0.0),
               targets=TARGETS)
    state16 = bs.branch(PROBLEM, [16.0], N=N_BASE)[0]
    if "a" in args.only:
        out["a_eigensolve"] = part_a(state16, rep)
        print("  (a) done", flush=True)
    if "b" in args.only:
        out["b_root"] = part_b(max(5, rep // 3))
        print("  (b) done", flush=True)
    spec = None
    if "c" in args.only or "e" in args.only:
        out["c_threshold"], spec = part_c(rep_c)
        print("  (c) done", flush=True)
    if "d" in args.only:
        out["d_scaling"] = part_d(state16, args.quick)
    if "e" in args.only and not args.skip_bvp:
        out["e_bvp_reference"] = part_e(spec, out["c_threshold"]["time_check_false"],
                                        args.quick)
        print("  (e) done", flush=True)
    if "f" in args.only:
        if "e_bvp_reference" in out:
            ref_d_w = out["e_bvp_reference"]["reference"]["d_w"]
        else:
            ref_d_w = T.find_threshold(PROBLEM, modes=MODES, N=96, N_base=160, check=False).d_w_over_h
        out["f_settings"] = part_f(ref_d_w, rep_c)
        print("  (f) done", flush=True)
    if "g" in args.only:
        out["g_newton"] = part_g(max(5, rep // 3))
        print("  (g) done", flush=True)
    C.write_json(NAME, out, args.out)
    report(out)


def report(out):
    if "a_eigensolve" in out:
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
    if "b_root" in out:
        b = out["b_root"]
        print(f"\n(b) one d_w(m) root, m = 7: Brent on [{b['bracket'][0]:.4g}, "
              f"{b['bracket'][1]:.4g}], {b['evaluations']} evaluations, d_w/h = {b['d_w']:.10g}")
        rows = [("_root (Brent only)", C.ms(b["time_root"]["median"]), f"< {b['target_ms']:g} ms",
                 b["verdict_root"]),
                ("threshold(modes=[7], check=False)", C.ms(b["time_threshold_modes7"]["median"]),
                 f"< {b['target_ms']:g} ms", b["verdict_threshold_modes7"]),
                ("  one base-state Newton, N_base = 96", C.ms(b["time_one_newton_N96"]["median"]),
                 "", ""),
                ("  one lambda_min, N = 48", C.ms(b["time_one_lambda_N48"]["median"]), "", "")]
        print(C.table(rows, ["case", "median", "target", ""]))
        print("  where the time goes (cumulative, _root):",
              ", ".join(f"{k} {1e3 * v:.1f} ms" for k, v in b["parts_root"].items()))
        print("  where the time goes (cumulative, threshold([7])):",
              ", ".join(f"{k} {1e3 * v:.1f} ms" for k, v in b["parts_threshold_modes7"].items()))
        C.print_profile(b["profile_root"], "(b) profile of _root")
        C.print_profile(b["profile_threshold_modes7"], "(b) profile of threshold(modes=[7])")
    if "c_threshold" in out:
        c = out["c_threshold"]
        print(f"\n(c) threshold over m = 3..14: m* = {c['m']}, d_w/h = {c['d_w']:.10g}, "
              f"drift {c['result']['drift']:.1e}, resolution change "
              f"{c['result']['resolution_change']:.1e}")
        rows = [("check=False", C.ms(c["time_check_false"]["median"]), f"< {c['target_s']:g} s",
                 c["verdict_check_false"]),
                ("check=True", C.ms(c["time_check_true"]["median"]), f"< {c['target_s']:g} s",
                 c["verdict_check_true"])]
        for be, v in c["check_false_other_backends"].items():
            rows.append((f"check=False, backend={be}", C.ms(v["time"]["median"]) if isinstance(v, dict)
                         else v, "", f"d_w diff {v['rel_diff_vs_dense']:.0e}" if isinstance(v, dict) else ""))
        print(C.table(rows, ["case", "median", "target", ""]))
        print("  where the time goes (cumulative, check=False):",
              ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in c["parts"].items()),
              "| calls:", c["calls"])
        C.print_profile(c["profile"], "(c) profile of threshold(check=False)")
    if "d_scaling" in out:
        d = out["d_scaling"]
        print(f"\n(d) eigen backends vs N (coupled, m = 7, d/h = {d['delta']:g}, k = 8, target 0); "
              "times in ms, [rel. error of lambda_min]")
        keys = ["reduced_dense", "reduced_sparse", "reduced_slepc", "full_dense", "full_sparse",
                "full_slepc", "full_slepc_aij", "full_slepc_svd"]

        def cell(v):
            if isinstance(v, dict):
                return f"{1e3 * v['time']:.1f} [{v['rel_diff_lambda']:.0e}]"
            return "skipped" if "skipped" in str(v) else "error"
        rows = [[r["N"], f"{r['size_reduced']}/{r['size_full']}",
                 f"{1e3 * r['time_assemble']:.1f}", f"{1e3 * r['time_smallest_dense']:.1f}"]
                + [cell(r[k]) for k in keys] for r in d["rows"]]
        print(C.table(rows, ["N", "size red/full", "assemble", "smallest()"] + keys))
        print(f"  accuracy in [] relative to lambda_min = {d['lambda_ref_N64']:.10g} "
              "(dense, reduced, N = 64)")
        if d["note"]:
            print("  " + d["note"])
        errs = {r[k] for r in d["rows"] for k in keys if isinstance(r.get(k), str)
                and r[k].startswith("error")}
        for e in sorted(errs):
            print("  " + e)
        print("  full_slepc: eigen.solve(K, M, 'slepc') with dense K; _aij: K as scipy.sparse "
              "(AIJ, PETSc LU); _svd: dense K with -st_pc_type svd")
    if "e_bvp_reference" in out:
        e = out["e_bvp_reference"]
        print("\n(e) reference threshold the classical way (solve_bvp + dense QZ, same operator)")
        print(f"  reference: spectral N = {e['reference']['N']}, N_base = "
              f"{e['reference']['N_base']}: m* = {e['reference']['m']}, d_w/h = "
              f"{e['reference']['d_w']:.10g}")
        print(f"  Profile path check at d/h = 16: |lambda(Profile) - lambda(BaseState)|/lambda = "
              f"{e['profile_path_check']['rel_diff']:.1e}")
        print(C.table([(f"{r['tol']:g}", r.get("nodes", "-"),
                        f"{r['implied_rel_dw_error']:.1e}" if "implied_rel_dw_error" in r else r.get("error"),
                        r.get("matched", "")) for r in e["tol_search"]],
                      ["tol", "nodes", "implied d_w err", "matched"]))
        rows = [("spectral threshold() (same run)", C.ms(e["spectral"]["time_same_run"]["median"]),
                 e["spectral"]["m"], f"{e['spectral']['d_w']:.10g}",
                 f"{e['spectral']['rel_error_m_star']:.1e}",
                 f"{e['spectral']['max_rel_error']:.1e}"),
                (f"solve_bvp (tol {e['bvp']['tol']:g}) + QZ, {e['bvp']['base_state_solves']} solves",
                 C.ms(e["bvp"]["seconds"]), e["bvp"]["m"], f"{e['bvp']['d_w']:.10g}",
                 f"{e['bvp']['rel_error_m_star']:.1e}", f"{e['bvp']['max_rel_error']:.1e}")]
        print(C.table(rows, ["case", "time", "m*", "d_w/h", "rel err d_w(m*)",
                             "max rel err (all m)"]))
        print(f"  solve_bvp at least as accurate as spectral for "
              f"{e['bvp']['modes_at_least_as_accurate']}/{len(e['bvp']['rel_error_vs_reference'])}"
              " modes (errors against the high-resolution spectral reference)")
        print(f"  ratio bvp / spectral = {e['ratio']:.1f}x (target >= {e['target_ratio']:g}x: "
              f"{e['verdict']})")
    if "f_settings" in out:
        f = out["f_settings"]
        print(f"\n(f) threshold(m = 3..14, check=False) with other public settings "
              f"(reference d_w/h = {f['reference_d_w']:.10g})")
        rows = []
        for r in f["rows"]:
            name = ", ".join(f"{k}={v:g}" for k, v in r["settings"].items()) or "defaults"
            if "error" in r:
                rows.append((name, "-", "-", r["error"][:70]))
            else:
                rows.append((name, C.ms(r["time"]["median"]), r["m"],
                             f"{r['rel_error_vs_reference']:.1e}"))
        print(C.table(rows, ["settings", "median", "m*", "d_w rel err"]))
    if "g_newton" in out:
        g = out["g_newton"]
        print(f"\n(g) find_threshold(m = 3..14, check=True): method newton against sweep, same run "
              f"(targets <= {g['target_s']:g} s and >= {g['target_ratio']:g}x)")
        rows = []
        for name, r in g["cases"].items():
            n, w = r["newton"], r["sweep"]
            rows.append((name, C.ms(n["time"]["median"]), C.ms(w["time"]["median"]),
                         f"{r['ratio']:.1f}x", f"m* {n['m']}/{w['m']}",
                         f"{r['rel_diff_d_w']:.1e}", f"m_c {n['m_c']:.4f}",
                         f"{r['verdict_time']}, {r['verdict_ratio']}"))
        print(C.table(rows, ["case", "newton", "sweep", "ratio", "m* n/s", "d_w diff",
                             "m_c", "time, ratio"]))


if __name__ == "__main__":
    main()
