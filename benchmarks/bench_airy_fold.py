"""Benchmark: the m-fold branch near d/h = 29.96 on the issue's example
(issue 17, its 30 h step), followed with the lift free on a chosen grid:
on 40 angular points it turns back in the lift there, on 48 it does not
(the turn is the angular grid's; benchmarks/README.md).

The last state of a stored branch (``follow --out``; the example: ``follow
--m 7 --nu 0.47 --x0 0.32 --a-over-lg 33.5 --tau 0 --d-range 12:30:37``) is
moved to a grid (default (80, 30, 40)), solved at two lifts (``--start`` and
``--start`` + 0.02 h), and followed from there by pseudo-arclength steps
(Newton on G(q, delta) = 0 and t . (q - q_k) + t_delta (delta - delta_k) = L,
t the secant in scaled unknowns, L fixed by ``--step`` of lift on the first
step).  At every step it prints and stores:

* delta, F~ and the energy E;
* the energy identity along the step, (E_k - E_{k-1}) / (F~_mean (delta_k -
  delta_{k-1})) - 1, which a path of equilibria of E meets to the grid's
  truncation (F~ = dE/d delta; docs/postbuckling.md section 5);
* of the four eigenvalues of the stability pencil J y = lambda M y nearest
  the shift -0.05 (``pencil.nearest``), the one nearest zero, and its mode:
  the field that carries most of it in scaled unknowns (W, Phi_in,
  Phi_out, R), the harmonic of that field, and each field's share.

The path stops two steps after delta turns (a fold in delta), or after
``--steps`` steps.  Nothing is asserted: the measurement is in
docs/postbuckling.md section 5 ("The 30 h step").

Run: ``.venv/bin/python benchmarks/bench_airy_fold.py --branch
.runs/ex.h5``; writes ``benchmarks/results/bench_airy_fold.json``
(441 s on one core at (80, 30, 40), another job on the other).
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time
from dataclasses import replace

import numpy as np

from postbuckling import store
from postbuckling.fvk import jacobian
from postbuckling.newton import solve, solve_bordered, unknown_sizes
from postbuckling.observables import energy, force
from postbuckling.pencil import SHIFT, mass, nearest
from postbuckling.refine import transfer

NAME = "bench_airy_fold"
FIELDS = ("W", "phi_in", "phi_out", "R")


def grid(text: str) -> tuple:
    try:
        n_in, n_out, n_theta = (int(v) for v in text.split(","))
    except ValueError:
        raise SystemExit(f"--grid: give n_in,n_out,n_theta (e.g. 80,30,40), not {text!r}")
    return n_in, n_out, n_theta


def lowest_mode(disc, q, delta, sizes) -> dict:
    """The pencil's eigenvalue nearest zero and where its mode lives."""
    J = jacobian(disc, q, delta)
    values, vectors = nearest(J, mass(disc, disc.basis, disc.unpack(q)), 4, SHIFT)
    i = int(np.argmin(np.abs(values)))
    y = vectors[:, i]
    y = (y / y[np.argmax(np.abs(y))]).real / sizes
    f = disc.unpack(y)
    share = {name: float(np.abs(getattr(f, name)).max()) for name in FIELDS}
    field = max(share, key=share.get)
    values_field = getattr(f, field)
    coefficients = disc.basis.to_coefficients @ (values_field.T if values_field.ndim == 2
                                                  else values_field[:, None])
    harmonic = int(disc.basis.wavenumbers[int(np.argmax(np.abs(coefficients).max(axis=1)))])
    return {"lowest": float(values[i].real), "field": field, "harmonic": harmonic,
            "field_shares": {k: v / share[field] for k, v in share.items()}}


def main():
    p = C.parser(__doc__.splitlines()[0])
    p.add_argument("--branch", required=True, help="a branch file of `follow --out`")
    p.add_argument("--grid", default="80,30,40", help="n_in,n_out,n_theta (default 80,30,40)")
    p.add_argument("--start", type=float, default=29.94, help="first lift, d/h (default 29.94)")
    p.add_argument("--step", type=float, default=0.002,
                   help="the first arclength step's change of d/h (default 0.002; "
                        "negative: back from --start + 0.02 h)")
    p.add_argument("--steps", type=int, default=24, help="most arclength steps (default 24)")
    args = p.parse_args()
    b = store.read_states(args.branch)
    last = b.steps[-1]
    if not args.start > last.d_over_h:
        raise SystemExit(f"--start: give a lift above the branch's last, d/h = {last.d_over_h:g}")
    n_in, n_out, n_theta = grid(args.grid)
    disc = replace(b.grid(last), n_in=n_in, n_out=n_out, n_theta=n_theta)
    q = transfer(b.grid(last), last.q, disc)
    t0 = time.perf_counter()
    d0 = last.d_over_h
    q = solve(disc, q, d0).q
    q_prev, d_prev = None, None
    for d in np.linspace(d0, args.start, max(1, int(np.ceil(abs(args.start - d0) / 0.1))) + 1)[1:]:
        guess = q if q_prev is None else q + (q - q_prev) * (d - d0) / (d0 - d_prev)
        q_prev, d_prev, q, d0 = q, d0, solve(disc, guess, d).q, d   # natural steps of <= 0.1 h
    qa = q
    qb = solve(disc, qa + (qa - q_prev) * 0.02 / (args.start - d_prev), args.start + 0.02).q
    da, db = args.start, args.start + 0.02
    sizes = unknown_sizes(disc, qb)
    rows = [{"d_over_h": d, "F_tilde": force(disc, x), "energy": energy(disc, x, d)}
            for d, x in ((da, qa), (db, qb))]
    turned, length, direction = None, None, 0.0
    for k in range(args.steps):
        tq, td = (qb - qa) / sizes, db - da
        norm = float(np.sqrt(tq @ tq + td ** 2))
        tq, td = tq / norm, td / norm
        # the first step's sign picks the direction; later steps follow the
        # secant of the last two points, which then points that way
        length = args.step / abs(td) if length is None else abs(length)
        guess_q, guess_d = qb + length * tq * sizes, db + length * td
        row = tq / sizes
        sol = solve_bordered(disc, guess_q, guess_d, row, td, float(row @ guess_q + td * guess_d))
        qa, da, qb, db = qb, db, sol.q, sol.delta
        F, E = force(disc, qb), energy(disc, qb, db)
        prev = rows[-1]
        identity = (E - prev["energy"]) / (0.5 * (F + prev["F_tilde"]) * (db - da)) - 1
        mode = lowest_mode(disc, qb, db, sizes)
        rows.append({"d_over_h": db, "F_tilde": F, "energy": E, "identity_along_step": identity,
                     "iterations": sol.iterations, **mode})
        print(f"step {k:2d}: d/h = {db:.7f}  F~ = {F:.6f}  identity along the step "
              f"{identity:+.2e}  pencil nearest zero {mode['lowest']:+.4f} "
              f"({mode['field']}, harmonic {mode['harmonic']})", flush=True)
        direction = direction if k else np.sign(db - da)
        if turned is None and np.sign(db - da) != direction:
            turned = {"after_step": k, "d_over_h_turn": da}
        if turned is not None and k >= turned["after_step"] + 2:
            break
    seconds = time.perf_counter() - t0
    summary = {"grid": [n_in, n_out, n_theta], "branch": args.branch, "fold": turned,
               "seconds": seconds}
    print("fold in d:", turned, f"({seconds:.0f} s)")
    C.write_json(NAME, {"summary": summary, "steps": rows, "env": C.environment()}, args.out)


if __name__ == "__main__":
    main()
