"""Benchmark: the contact as a variational inequality on a fixed grid (issue 11).

Why the 2-D solver tracks the detachment line instead of solving the
complementarity problem on a fixed grid (docs/postbuckling.md section 1):
the axisymmetric lifted sheet of the Fig. 2 sheet (frictionless) is solved
here as the bound-constrained system W >= 0 with PETSc's SNES
``vinewtonrsls`` on a uniform finite-difference grid of x0 < x < A, and R
and F are compared with basestates (N = 160) as the grid is refined.

Unknowns W, M = grad^2 W and Psi = x sigma_rr at x_i = x0 + i h:

    (1/x)(x M')' - (1/x)(Psi W')' + 1 = p >= 0,  W >= 0,  p W = 0
    M = W'' + W'/x
    x Psi'' + Psi' - Psi/x + 6 (1 - nu^2) W'^2 = 0

(conservative second-order differences), with W = delta, W' = 0 and
Psi' = Psi/x0 at x0, the free edge W'' + nu W'/x = 0, (grad^2 W)' = 0 and
Psi = 0 at A; the row of W_i is the vertical balance at x_i, so the VI
pairs the bound W_i >= 0 with p_i >= 0.  R is the first grid point in
contact, F~ = 2 pi x0 M'(x0) + pi x0^2.  The Jacobian is the complex step
of the residual with a 5-colouring (every row involves the unknowns of
points i-2 .. i+2 only).  Nothing is asserted.

Run: ``.venv/bin/python benchmarks/bench_vi_contact.py [--quick]``; writes
``benchmarks/results/bench_vi_contact.json``.
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time

import numpy as np
import scipy.sparse as sp

import basestates
from postbuckling.validate import FIG2

NAME = "bench_vi_contact"
#: the continuation in d/h (the active set moves about one point per Newton
#: iteration, so the steps stay small)
LIFTS = tuple(0.5 * 1.15 ** k for k in range(20)) + (8.0,)
GRIDS = (250, 500, 1000, 2000, 4000)


def residual(z, n, delta, pr):
    x0, A, nu = pr.x0, pr.A, pr.nu
    h = (A - x0) / n
    x = x0 + h * np.arange(n + 1)
    W, M, P = z[:n + 1], z[n + 1:2 * n + 2], z[2 * n + 2:]
    xp, xm = x[1:-1] + h / 2, x[1:-1] - h / 2
    i = slice(1, n)
    rW = np.empty_like(W)
    rM = np.empty_like(M)
    rP = np.empty_like(P)
    rW[0] = W[0] - delta
    flux_p = P[1:-1] * 0 + (P[1:-1] + P[2:]) / 2 * (W[2:] - W[1:-1]) / h
    flux_m = (P[1:-1] + P[:-2]) / 2 * (W[1:-1] - W[:-2]) / h
    rW[i] = ((xp * (M[2:] - M[1:-1]) - xm * (M[1:-1] - M[:-2])) / h ** 2
             - (flux_p - flux_m) / h) / x[i] + pr.gravity
    rW[n] = (3 * M[n] - 4 * M[n - 1] + M[n - 2]) / (2 * h)          # (grad^2 W)'(A) = 0
    rM[0] = (-3 * W[0] + 4 * W[1] - W[2]) / (2 * h)                 # W'(x0) = 0
    rM[i] = M[i] - (xp * (W[2:] - W[1:-1]) - xm * (W[1:-1] - W[:-2])) / (x[i] * h ** 2)
    Wa = (3 * W[n] - 4 * W[n - 1] + W[n - 2]) / (2 * h)
    rM[n] = M[n] - (1 - nu) * Wa / A                                # moment W'' + nu W'/x = 0
    rP[0] = (-3 * P[0] + 4 * P[1] - P[2]) / (2 * h) - P[0] / x0
    Wx = (W[2:] - W[:-2]) / (2 * h)
    rP[i] = (x[i] * (P[2:] - 2 * P[1:-1] + P[:-2]) / h ** 2 + (P[2:] - P[:-2]) / (2 * h)
             - P[i] / x[i] + 0.5 * pr.kappa * Wx ** 2)
    rP[n] = P[n]
    return np.concatenate([rW, rM, rP])


def jacobian(z, n, delta, pr):
    """Complex step with a 5-colouring of each block (rows see points i-2..i+2)."""
    size = 3 * (n + 1)
    rows, cols, vals = [], [], []
    pos = np.arange(n + 1)
    for block in range(3):
        for c in range(5):
            j = np.arange(c, n + 1, 5)
            dz = np.zeros(size, complex)
            dz[block * (n + 1) + j] = 1e-30j
            d = residual(z + dz, n, delta, pr).imag / 1e-30
            for rb in range(3):
                col = c + 5 * np.round((pos - c) / 5).astype(int)
                ok = (col >= 0) & (col <= n) & (np.abs(col - pos) <= 2)
                r = rb * (n + 1) + pos[ok]
                rows.append(r)                     # the whole band, zeros included
                cols.append(block * (n + 1) + col[ok])
                vals.append(d[r])
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(size, size))


def plate_guess(n, delta, pr):
    h = (pr.A - pr.x0) / n
    x = pr.x0 + h * np.arange(n + 1)
    X = 2 ** 1.5 * delta ** 0.25
    xi = np.minimum(x / X, 1)
    W = delta * (1 - xi ** 4 + 4 * xi ** 2 * np.log(xi))
    return np.concatenate([W, np.zeros(n + 1), np.zeros(n + 1)])


def solve_vi(n, lifts, pr):
    from petsc4py import PETSc
    size = 3 * (n + 1)
    z0 = plate_guess(n, lifts[0], pr)
    x = PETSc.Vec().createSeq(size)
    x.setArray(z0)
    f = x.duplicate()
    lo, hi = x.duplicate(), x.duplicate()
    low = np.full(size, PETSc.NINFINITY)
    low[1:n + 1] = 0.0                       # W_i >= 0 (W_0 = delta is an equation)
    lo.setArray(low)
    hi.set(PETSc.INFINITY)
    J0 = jacobian(z0, n, lifts[0], pr)
    A = PETSc.Mat().createAIJ(size=(size, size), csr=(J0.indptr, J0.indices, J0.data))
    state = {"delta": lifts[0]}

    def fun(snes, X, F):
        F.setArray(residual(X.getArray(readonly=True), n, state["delta"], pr))

    def jac(snes, X, Jm, P):
        J = jacobian(X.getArray(readonly=True).copy(), n, state["delta"], pr)
        P.zeroEntries()
        P.setValuesCSR(J.indptr, J.indices, J.data)
        P.assemble()

    snes = PETSc.SNES().create(comm=PETSc.COMM_SELF)
    snes.setType("vinewtonrsls")
    snes.setFunction(fun, f)
    snes.setJacobian(jac, A, A)
    snes.setVariableBounds(lo, hi)
    # the balance row of W_i has no W_i term while Psi = 0: LU reordered for
    # a nonzero diagonal (MatReorderForNonzeroDiagonal), then GMRES on top
    opts = PETSc.Options()
    opts["pc_factor_nonzeros_along_diagonal"] = 1e-14
    snes.getKSP().setType("gmres")
    snes.getKSP().getPC().setType("lu")
    snes.getKSP().setTolerances(rtol=1e-13)
    snes.setFromOptions()
    snes.setTolerances(rtol=1e-12, atol=1e-9, max_it=300)
    out, its = {}, 0
    h = (pr.A - pr.x0) / n
    for d in lifts:
        state["delta"] = d
        snes.solve(None, x)
        z = x.getArray(readonly=True).copy()
        W, M = z[:n + 1], z[n + 1:2 * n + 2]
        contact = np.nonzero(W[1:] <= 1e-12 * d)[0]
        R = pr.x0 + h * (contact[0] + 1)
        Mx = (-3 * M[0] + 4 * M[1] - M[2]) / (2 * h)
        F = 2 * np.pi * pr.x0 * Mx + np.pi * pr.x0 ** 2 * pr.gravity
        its += snes.getIterationNumber()
        out[d] = dict(R=R, F=F, reason=snes.getConvergedReason(), its=its)
        if snes.getConvergedReason() < 0:
            break
    return out


def main():
    args = C.parser(__doc__.splitlines()[0]).parse_args()
    pr = FIG2
    ref = basestates.solve(pr, LIFTS[-1], N=160)
    grids = GRIDS[:3] if args.quick else GRIDS
    rows, data = [], []
    for n in grids:
        t0 = time.perf_counter()
        res = solve_vi(n, LIFTS, pr)
        res = res.get(LIFTS[-1], list(res.values())[-1])
        t = time.perf_counter() - t0
        h = (pr.A - pr.x0) / n
        eR, eF = abs(res["R"] / ref.X - 1), abs(res["F"] / ref.F - 1)
        rows.append([n, f"{h:.4f}", f"{res['R']:.5f}", f"{eR:.1e}", f"{res['F']:.4f}",
                     f"{eF:.1e}", res["reason"], res["its"], f"{t:.1f}"])
        data.append(dict(n=n, h=h, R=res["R"], F=res["F"], err_R=eR, err_F=eF,
                         reason=res["reason"], its=res["its"], seconds=t))
    print(f"d/h = {LIFTS[-1]:g}, Fig. 2 sheet frictionless; basestates N = 160: "
          f"R/l_g = {ref.X:.6f}, F~ = {ref.F:.4f}")
    print(C.table(rows, ["points", "h / l_g", "R", "err R", "F~", "err F", "reason", "Newton its", "s"]))
    if len(data) > 1:
        p = np.polyfit(np.log([d["h"] for d in data]), np.log([d["err_F"] for d in data]), 1)[0]
        print(f"observed order of the force error: {p:.2f}")
    C.write_json(NAME, dict(env=C.environment(), lift=LIFTS[-1], reference=dict(R=ref.X, F=ref.F),
                            grids=data), args.out)


if __name__ == "__main__":
    main()
