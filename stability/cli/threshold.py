"""``python -m stability threshold``: one wrinkling threshold."""
from __future__ import annotations

import json
import math
import sys

from basestates.arguments import add_problem_arguments, problem_from_args
from harness.files import check_output, save
from harness.jsonable import jsonable
from harness.options import EXIT_NOT_CONVERGED, EXIT_OK, EXIT_WRITE, computing

from ..settings import DEFAULTS
from ..threshold import find_threshold
from .options import add_solver_arguments, settings_from_args

__all__ = ["add_parser", "run"]


def add_parser(sub):
    p = sub.add_parser("threshold", help="wrinkling threshold m*, d_w of one sheet",
                       description="Wrinkling threshold: the first mode m* to go unstable "
                                   "as the lift d grows, d_w / h, and the per-mode d_w(m).")
    add_problem_arguments(p, outer=False)
    add_solver_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="FILE.json",
                   help="also save the result (the JSON object plus the eigenmode f(x), "
                        "phi(x) and the base-state profile at threshold) to this file")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    p.set_defaults(run=run)
    return p


def _save(path, out, res) -> int:
    pair, prof = res.eigenpair, res.base_state.profile()
    data = dict(out, eigenmode=dict(x=pair.x, f=pair.f, phi=pair.phi, lambda_=pair.value),
                base_state=prof.to_dict(),
                units="x = r/l_g, W = w/h, stresses in B/(h l_g^2), u_r in h^2/l_g; "
                      "d_w and lengths without _over_ in metres")
    text = json.dumps(jsonable(data))
    return EXIT_OK if save(path, lambda p: p.write_text(text), text) else EXIT_WRITE


def _checks(res) -> str:
    if not res.checked:
        return (f"  checks: not checked (--no-check); base state resolved: "
                f"{res.base_state.converged}")
    return (f"  checks: drift ratio {res.drift:.1e}, d_w change N -> 3N/2 "
            f"{res.resolution_change:.1e}, converged: {res.converged}")


def _edge_warning(res) -> str | None:
    if not res.edge:
        return None
    s = res.settings
    side = "above" if res.m == s.modes[-1] else "below"
    return (f"  WARNING: m* = {res.m} is the {'last' if side == 'above' else 'first'} of the "
            f"searched modes {s.modes[0]}..{s.modes[-1]} (m_c = {res.m_continuous:.3f}): the "
            f"minimum of d_w(m) may lie {side} them; widen --modes (converged: False)")


def run(args) -> int:
    if args.out:
        check_output(args.out, "--out", overwrite=args.overwrite, suffixes=(".json",))
    problem, sheet = problem_from_args(args)
    settings = settings_from_args(args)
    if args.modes is not None and not settings.table:
        settings = settings.with_(table=True)      # --modes given: the per-mode table
    with computing():
        res = find_threshold(problem, settings)
    out = res.to_dict()
    d_star, why = res.d_star_over_h, res.d_star_note
    if sheet is not None:
        out.update(d_w=res.d_w_over_h * sheet.h, h=sheet.h, l_g=sheet.l_g, mu=sheet.mu,
                   R=res.base_state.X * sheet.l_g)
        for row in out["modes"]:
            row["d_w"] = None if row["d_w_over_h"] is None else row["d_w_over_h"] * sheet.h
    code = _save(args.out, out, res) if args.out else EXIT_OK
    if code:
        return code
    if args.json:
        print(json.dumps(out))
        return _verdict(res)
    A = "inf" if math.isinf(problem.A) else f"{problem.A:.4g}"
    print(f"wrinkling threshold, model {res.model}, backend {res.backend}, N = {res.N} "
          f"(base {res.N_base})")
    print(f"  nu = {problem.nu:g}, x0 = r_ind/l_g = {problem.x0:.4g}, a/l_g = {A}, "
          f"tau = {problem.tau:.4g}")
    print(f"  m* = {res.m}   d_w / h = {res.d_w_over_h:.6f}   R / l_g = {res.base_state.X:.5f}"
          f"   (method {res.method})")
    cont = f"   d_w(m_c) / h = {res.d_w_continuous:.6f}" if res.d_w_continuous is not None else \
        "   (parabola through three modes)"
    print(f"  m_c = {res.m_continuous:.4f}{cont}")
    if res.fallback:
        print(f"  note: {res.fallback}")
    if sheet is not None:
        print(f"  d_w = {out['d_w'] * 1e3:.4f} mm  (h = {sheet.h * 1e3:g} mm, "
              f"l_g = {sheet.l_g * 1e3:.4g} mm, mu = {sheet.mu:g})")
    st = res.base_state
    front = "whole contact region slides" if st.complete_slip \
        else f"sliding zone to r*/l_g = {st.slip_front:.4g}, stuck beyond"
    onset = f"d*/h = {d_star:.5g}" if d_star is not None else f"d* not found ({why})"
    print(f"  slip {problem.slip}: at threshold {front}; {onset}")
    print(_checks(res))
    warning = _edge_warning(res)
    if warning:
        print(warning)
    full = res.settings.table or res.method == "sweep"
    print("     m   d_w/h" + ("" if full else "   (the integers around m_c; --table for all "
                                             "modes)"))
    for t in res.modes:
        mark = "  <- m*" if t.m == res.m else ""
        val = (f"   stable up to d/h = {t.stable_to:.4g}" if t.d_w_over_h is None
               else f"{t.d_w_over_h:9.4f}")
        print(f"  {t.m:4d} {val}{mark}")
    return _verdict(res)


def _verdict(res) -> int:
    """Exit code 1, saying why, when the result is not converged."""
    if res.converged is not False:
        return EXIT_OK
    if res.edge:
        why = (f"m* = {res.m} is an end of the searched modes {res.settings.modes[0]}.."
               f"{res.settings.modes[-1]}: widen --modes")
    elif not res.base_state.converged:
        why = "the base state at threshold is not resolved: raise --N-base"
    else:
        s = res.settings
        why = (f"the resolution check failed (drift ratio {res.drift:.1e}, tolerance "
               f"{s.drift_tol:g}; N -> 3N/2 change of d_w {res.resolution_change:.1e}, "
               f"tolerance {s.resolution_tol:g}): ")
        if s.N > 2 * DEFAULTS.N:     # beyond 2 x the default: rounding, not resolution
            why += (f"at N = {s.N} the rounding error of the fourth-order collocation "
                    f"grows with N (drift 1e-8 at N = 96, 1e-4 at N = 170 on the default "
                    f"problem): lower --N (48-96), raise --N-base if the base state needs it")
        else:
            why += "raise --N and --N-base"
    print(f"error: the threshold is not converged: {why}", file=sys.stderr)
    return EXIT_NOT_CONVERGED
