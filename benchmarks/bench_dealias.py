"""Benchmark: the pointwise residual of a wrinkled state off the angular grid,
collocated and in the Galerkin form with the 3/2 rule (issue 17, item 2).

The m = 7 state of the Fig. 2 sheet (frictionless) at d/h = 20, solved at
n_theta = 8, 12, 16 (n_in = 64) in each form, is interpolated (its cosine
series, ``refine.transfer``) onto 40 angular points, where the collocated
equations are evaluated (``fvk.row_blocks``): the largest W-equation row
relative to the largest term grad^4 W, and the same for the Phi equation,
near the punch (the first six rows) and elsewhere; with the angular tail
and F~, R_max.  Nothing is asserted.

Run: ``.venv/bin/python benchmarks/bench_dealias.py``; writes
``benchmarks/results/bench_dealias.json`` (about 3 minutes).
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import numpy as np

from postbuckling import DEFAULTS, follow
from postbuckling.fvk import Discretisation, projection, row_blocks
from postbuckling.mapped import along_s
from postbuckling.refine import transfer
from postbuckling.validate import FIG2

NAME = "bench_dealias"
LIFT = 20.0
N_THETA = (8, 12, 16)
FINE = 40


def off_grid(disc, q, delta):
    """(W rows, Phi rows): max relative residual near the punch and elsewhere."""
    fine = Discretisation(disc.problem, disc.m, disc.n_in, disc.n_out, FINE)
    f = fine.unpack(transfer(disc, q, fine))
    blocks = row_blocks(fine, f, delta)
    inner, _ = fine.patches(f.R)
    P = projection(fine.n_in)
    sc = ((inner.length / 2) ** 4)[None, :]
    out = []
    for block, field in ((blocks[0], f.W), (blocks[2], f.phi_in)):
        term = np.abs(sc * along_s(P, inner.biharmonic(field))).max()
        rel = np.abs(block).max(axis=1) / term
        out.append((float(rel[:6].max()), float(rel[6:].max())))
    return out


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    rows, records = [], []
    for dealias in (False, True):
        for n in N_THETA:
            s = DEFAULTS.with_(n_theta=n, dealias=dealias)
            b = follow(FIG2, 7, [LIFT], s)
            st = b.steps[-1]
            (w_punch, w_rest), (p_punch, p_rest) = off_grid(b.grid(st), st.q, st.d_over_h)
            form = "3/2 rule" if dealias else "collocation"
            rows.append([form, n, f"{max(w_punch, w_rest):.1e}", f"{w_punch:.1e}",
                         f"{max(p_punch, p_rest):.1e}", f"{st.angular_tail:.1e}",
                         f"{st.F_tilde:.8f}", f"{st.R_max_over_lg:.7f}"])
            records.append(dict(dealias=dealias, n_theta=n, w_near_punch=w_punch,
                                w_elsewhere=w_rest, phi_near_punch=p_punch,
                                phi_elsewhere=p_rest, angular_tail=st.angular_tail,
                                F_tilde=st.F_tilde, R_max=st.R_max_over_lg))
    print(f"residual off the grid at d/h = {LIFT:g} (m = 7, Fig. 2 sheet, n_in = "
          f"{DEFAULTS.n_in}; on {FINE} angular points, relative to the largest grad^4 term)")
    print(C.table(rows, ["form", "n_theta", "W eq.", "W eq. near punch", "Phi eq.",
                         "angular tail", "F~", "R_max/l_g"]))
    C.write_json(NAME, dict(env=C.environment(), lift=LIFT, rows=records), args.out)


if __name__ == "__main__":
    main()
