"""The base state by scipy.integrate.solve_bvp: the classical reference.

The same ODE system as :mod:`basestates.lifted` (docs/derivation.md section 2), as a
first-order system for y = (W, W', W'', Psi, Psi') with the unknown parameters
p = (F, X), the lifted disk [x0, X] mapped to s in [0, 1], x = x0 + (X - x0) s:

    W'''  = [F / (2 pi) - g x^2 / 2 + Psi W' - W'' + W' / x] / x
    Psi'' = [-Psi' + Psi / x - 6 (1 - nu^2) W'^2] / x

(d/ds = (X - x0) d/dx), with the seven boundary conditions

    s = 0:  W = delta, W' = 0, Psi' = Psi / x0
    s = 1:  W = W' = W'' = 0, Psi' = alpha(X) Psi + beta(X)   (basestates.contact.robin;
            A = inf, tau = 0: Psi' = -Psi / X, the sliding Robin condition).

Exact Jacobians (fun_jac, bc_jac) are supplied by default, which is the
fastest way to run solve_bvp; ``jac=False`` lets it use finite differences.

Why this is kept in the benchmarks although they call no solver copies: it is an
independent reference, not a copy of :mod:`basestates`.  Only the ODEs and their
boundary conditions (the physics, docs/derivation.md) and the contact law
``basestates.contact.robin`` are shared; the discretisation (scipy's collocation on
an adaptive mesh instead of the Chebyshev spectral lifted formulation), the
nonlinear solver and its tolerances are scipy's.  It is the reference to beat of
bench_basestate.py and the independent base state of bench_threshold_bvp.py.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_bvp

from basestates import Problem, chebyshev as cheb, contact

__all__ = ["BVPState", "solve", "plate_guess", "continuation", "to_profile"]


class BVPState:
    """A solve_bvp solution with the scalars the benchmarks compare."""

    def __init__(self, problem, delta, sol, tol, seconds):
        self.problem = problem
        self.delta = float(delta)
        self.sol = sol
        self.tol = tol
        self.seconds = seconds
        self.F, self.X = (float(v) for v in sol.p)
        self.nodes = int(sol.x.size)
        self.status = int(sol.status)
        self.success = bool(sol.success)

    def guess(self, max_nodes: int | None = None):
        """(s, y, p) for the next solve: the solution on its own mesh, thinned to at
        most ``max_nodes`` nodes (solve_bvp only ever adds nodes, so an unthinned
        continuation drags an ever finer mesh along)."""
        s = self.sol.x
        if max_nodes is not None and s.size > max_nodes:
            k = int(math.ceil((s.size - 1) / (max_nodes - 1)))
            s = np.unique(np.concatenate([s[::k], s[-1:]]))
            return s, self.sol.sol(s), self.sol.p
        return s, self.sol.y, self.sol.p

    def fields(self, x):
        """W, W', W'', Psi, Psi' at physical points x in [x0, X]."""
        x0 = self.problem.x0
        s = (np.asarray(x, float) - x0) / (self.X - x0)
        return self.sol.sol(np.clip(s, 0.0, 1.0))


def _system(problem: Problem, delta: float):
    x0 = problem.x0
    kap = problem.kappa
    grav = problem.gravity
    tpi = 2.0 * math.pi

    def fun(s, y, p):
        F, X = p
        L = X - x0
        x = x0 + L * s
        W1, W2, P, P1 = y[1], y[2], y[3], y[4]
        W3 = (F / tpi - grav * x * x / 2.0 + P * W1 - W2 + W1 / x) / x
        P2 = (-P1 + P / x - 0.5 * kap * W1 * W1) / x
        return L * np.vstack([W1, W2, W3, P1, P2])

    def fun_jac(s, y, p):
        F, X = p
        L = X - x0
        x = x0 + L * s
        W1, W2, P, P1 = y[1], y[2], y[3], y[4]
        m = s.size
        NW = F / tpi - grav * x * x / 2.0 + P * W1 - W2 + W1 / x
        NP = -P1 + P / x - 0.5 * kap * W1 * W1
        W3 = NW / x
        P2 = NP / x
        dfdy = np.zeros((5, 5, m))
        dfdy[0, 1] = L
        dfdy[1, 2] = L
        dfdy[2, 1] = L * (P + 1.0 / x) / x
        dfdy[2, 2] = -L / x
        dfdy[2, 3] = L * W1 / x
        dfdy[3, 4] = L
        dfdy[4, 1] = -L * kap * W1 / x
        dfdy[4, 3] = L / (x * x)
        dfdy[4, 4] = -L / x
        dfdp = np.zeros((5, 2, m))
        dfdp[2, 0] = L / (tpi * x)
        # d/dX of L * g(x(s)): g + L * dg/dx * s
        dW3 = (-grav * x - W1 / (x * x)) / x - NW / (x * x)
        dP2 = (-P / (x * x)) / x - NP / (x * x)
        g = np.vstack([W1, W2, W3, P1, P2])
        dg = np.vstack([W2, W3, dW3, P2, dP2])
        dg[0] = 0.0
        dg[1] = 0.0
        dg[3] = 0.0
        # components 0, 1, 3 of g are y entries: no explicit x dependence
        dfdp[:, 1] = g + L * dg * s
        return dfdy, dfdp

    def bc(ya, yb, p):
        F, X = p
        alpha, beta = contact.robin(problem, X)
        return np.array([ya[0] - delta, ya[1], ya[4] - ya[3] / x0,
                         yb[0], yb[1], yb[2], yb[4] - alpha * yb[3] - beta])

    def bc_jac(ya, yb, p):
        F, X = p
        alpha, beta = contact.robin(problem, X)
        dya = np.zeros((7, 5))
        dyb = np.zeros((7, 5))
        dp = np.zeros((7, 2))
        dya[0, 0] = 1.0
        dya[1, 1] = 1.0
        dya[2, 4] = 1.0
        dya[2, 3] = -1.0 / x0
        dyb[3, 0] = dyb[4, 1] = dyb[5, 2] = 1.0
        dyb[6, 4] = 1.0
        dyb[6, 3] = -alpha
        h = 1e-30                      # complex step through contact.robin
        a_c, b_c = contact.robin(problem, X + 1j * h)
        dp[6, 1] = -(np.imag(a_c) / h) * yb[3] - np.imag(b_c) / h
        return dya, dyb, dp

    return fun, fun_jac, bc, bc_jac


def plate_guess(problem: Problem, delta: float, m: int = 41):
    """The linear-plate profile (Eqs. 15-17), the start of a continuation."""
    X = problem.x0 + 2.0 ** 1.5 * delta ** 0.25
    s = np.linspace(0.0, 1.0, m)
    with np.errstate(divide="ignore", invalid="ignore"):
        lg = np.where(s > 0, np.log(s), 0.0)
    L = X - problem.x0
    W = delta * (1 - s ** 4 + 4 * s ** 2 * lg)
    W1 = delta * (-4 * s ** 3 + 8 * s * lg + 4 * s) / L
    W2 = delta * (-12 * s ** 2 + 8 * lg + 12) / L ** 2
    y = np.vstack([W, W1, W2, np.zeros(m), np.zeros(m)])
    F = 4.0 * math.pi * math.sqrt(delta) + math.pi * problem.x0 ** 2
    return s, y, np.array([F, X])


#: nodes of the guess handed on from a neighbouring solution (see BVPState.guess)
GUESS_NODES = 100


def solve(problem: Problem, delta: float, guess, tol: float, jac: bool = True,
          max_nodes: int = 200000, guess_nodes: int | None = GUESS_NODES) -> BVPState:
    """One solve_bvp run from guess = (s, y, p) or a neighbouring BVPState."""
    if isinstance(guess, BVPState):
        guess = guess.guess(guess_nodes)
    s, y, p = guess
    fun, fun_jac, bc, bc_jac = _system(problem, delta)
    t0 = time.perf_counter()
    sol = solve_bvp(fun, bc, s, y, p=p, fun_jac=fun_jac if jac else None,
                    bc_jac=bc_jac if jac else None, tol=tol, bc_tol=tol,
                    max_nodes=max_nodes)
    return BVPState(problem, delta, sol, tol, time.perf_counter() - t0)


def continuation(problem: Problem, deltas, tol: float, jac: bool = True, start=None,
                 max_ratio: float = 1.3, d_start: float = 0.05,
                 guess_nodes: int | None = GUESS_NODES):
    """Natural-parameter continuation, each solve from the previous solution.

    Steps are at most ``max_ratio`` in delta (as in basestates.branch);
    returns the states at the requested deltas.
    """
    deltas = [float(d) for d in np.atleast_1d(deltas)]
    if start is None:
        d0 = min(d_start, deltas[0])
        cur = solve(problem, d0, plate_guess(problem, d0), tol, jac)
    else:
        cur = start
    out = []
    for target in deltas:
        while cur.delta < target * (1 - 1e-14):
            nxt = min(target, cur.delta * max_ratio)
            cur = solve(problem, nxt, cur, tol, jac, guess_nodes=guess_nodes)
            if not cur.success:
                raise RuntimeError(f"solve_bvp failed at delta = {nxt:g} (tol {tol:g}): "
                                   f"{cur.sol.message}")
        out.append(cur)
    return out


def to_profile(state: BVPState, n: int = 96):
    """The solve_bvp state sampled on n Chebyshev nodes, as a stability.Profile."""
    from stability import Profile
    x = cheb.to_interval(cheb.nodes(n), state.problem.x0, state.X)
    W, W1, W2, P, P1 = state.fields(x)
    return Profile(x=x, sigma_rr=P / x, sigma_tt=P1, slope=W1, curvature=W2,
                   nu=state.problem.nu)
