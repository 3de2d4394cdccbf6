"""The birth of a ruck: a heavy extensible strip on a frictionless plane
under end-shortening (issue 20's 1-D benchmark, docs/postbuckling.md section 10).

Plane strain, small slopes (the 1-D Foppl-von Karman beam).  Lengths and the
deflection w over the elasto-gravity length l_ec = (B / (rho g h))^(1/3),
forces per unit width over B / l_ec^2.  The strip of length L rests on the
plane (w >= 0) with its ends held flat, w = w' = 0, and pushed together by
Delta.  Without friction the in-plane force is uniform, a compression T, so

    w'''' + T w'' + 1 = p,      w >= 0,  p >= 0,  p w = 0,
    Delta = s T + int w'^2 / 2 dx,        s = (L / l_ec) (h / l_ec)^2 / 12,

s the strip's compliance in these units (its elastic shortening per unit
compression, L / (E h / (1 - nu^2)) times B / l_ec^3).

Closed form of a ruck (a lifted interval |x| < l; :func:`ruck`): there
w = A cos(k x) + C - x^2 / (2 T), k = T^(1/2), and w = w' = w'' = 0 at x = l
(contact, slope and moment continuous) give tan(k l) = k l, so k l = MU =
4.4934..., and the excess length

    int w'^2 / 2 = (5/6) MU^3 T^(-7/2)

(the cross term of the integral vanishes because tan MU = MU).  The
inextensible strip (s = 0) needs T -> inf for a vanishing ruck: the paradox
Lee, Le Gouellec & Vella (2015) resolve by extensibility.  With s > 0,
Delta(T) = s T + (5/6) MU^3 T^(-7/2) has a minimum: rucks exist only for

    Delta >= Delta* = (9/7) s T*,    T* = (35 MU^3 / (12 s))^(2/9)

(:func:`fold`), a finite end-shortening; the flat state (T = Delta / s)
exists for every Delta and is stable against small perturbations (lifting
costs weight at first order), so the ruck is born at finite amplitude.  The
energy of the ruck state equals the flat state's at the Maxwell point
Delta_M > Delta* (:func:`maxwell`).

The numerical check (:func:`solve`) is the complementarity problem itself on
a uniform finite-difference grid, solved as a variational inequality by
PETSc's SNES ``vinewtonrsls`` (w_i >= 0 paired with the balance row
p_i = F_i(w) >= 0): no contact point is assumed, the active set is found.
At a given T the problem is linear in w; :func:`numerical_fold` minimises
Delta(T) over T (Brent) on the ruck branch.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize

__all__ = ["MU", "Ruck", "ruck", "shortening", "fold", "maxwell", "Strip", "solve",
           "numerical_fold"]

#: the first positive root of tan(mu) = mu: k l of a ruck
MU = float(optimize.brentq(lambda m: math.tan(m) - m, 4.4, 4.5))


@dataclass(frozen=True)
class Ruck:
    """The closed-form ruck at compression T (module docstring).

    T : compression;  half_length : l = MU / T^(1/2);  height : w(0);
    excess : int w'^2 / 2 over the ruck;  A, C : w = A cos(k x) + C - x^2 / (2 T)
    """

    T: float
    half_length: float
    height: float
    excess: float
    A: float
    C: float

    def w(self, x):
        """The deflection at x (0 outside the ruck)."""
        x = np.abs(np.asarray(x, dtype=float))
        k = math.sqrt(self.T)
        inside = self.A * np.cos(k * x) + self.C - x ** 2 / (2 * self.T)
        return np.where(x < self.half_length, inside, 0.0)

    def energy(self, s: float) -> float:
        """Bending + gravity of the ruck + stretching s T^2 / 2 of the strip."""
        k, l = math.sqrt(self.T), self.half_length

        def density(x):
            w2 = -self.A * k * k * math.cos(k * x) - 1 / self.T
            return 0.5 * w2 ** 2 + float(self.w(x))

        bend_grav = 2 * integrate.quad(density, 0, l, epsabs=0, epsrel=1e-13)[0]
        return bend_grav + s * self.T ** 2 / 2


def ruck(T: float) -> Ruck:
    """The ruck of the compression T > 0 (module docstring)."""
    if not (math.isfinite(T) and T > 0):
        raise ValueError(f"T = {T!r}: the compression must be finite and > 0")
    k = math.sqrt(T)
    l = MU / k
    A = -l / (T * k * math.sin(MU))                   # from w'(l) = 0
    C = l * l / (2 * T) - A * math.cos(MU)            # from w(l) = 0
    return Ruck(T, l, A + C, 5 / 6 * MU ** 3 * T ** -3.5, A, C)


def shortening(T: float, s: float) -> float:
    """The end-shortening Delta = s T + (5/6) MU^3 T^(-7/2) of the ruck state."""
    return s * T + ruck(T).excess


def _check_s(s):
    if not (math.isfinite(s) and s > 0):
        raise ValueError(f"s = {s!r}: the strip's compliance (L / l_ec)(h / l_ec)^2 / 12 "
                         "must be finite and > 0 (s = 0 is the inextensible strip, which "
                         "has no finite threshold)")


def fold(s: float) -> tuple:
    """(T*, Delta*): the smallest end-shortening with a ruck, and its compression."""
    _check_s(s)
    T = (35 * MU ** 3 / (12 * s)) ** (2 / 9)
    return T, 9 / 7 * s * T


def maxwell(s: float) -> tuple:
    """(T_M, Delta_M): where the ruck state's energy equals the flat state's,
    Delta^2 / (2 s), on the stable (large-ruck, T < T*) branch.  At the fold
    the ruck costs more than the flat state; lowering T (a larger ruck) the
    gap changes sign once.  Every length scales out: T_M / T* = 0.7955 for
    any s."""
    T_star, _ = fold(s)

    def gap(T):
        return ruck(T).energy(s) - shortening(T, s) ** 2 / (2 * s)

    hi = T_star
    lo = 0.7 * hi
    while gap(lo) > 0:
        hi, lo = lo, 0.7 * lo
        if lo < 1e-6 * T_star:
            raise RuntimeError(f"s = {s:g}: no Maxwell point above 1e-6 T*")
    T = optimize.brentq(gap, lo, hi, xtol=1e-14 * T_star, rtol=1e-14)
    return T, shortening(T, s)


# ------------------------------------------------------- the VI numerics ----

@dataclass(frozen=True)
class Strip:
    """The finite strip of the numerical check: its length L / l_ec and its
    grid (n intervals on the half 0 < x < L / 2, the ruck centred at 0)."""

    length: float
    n: int

    def __post_init__(self):
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"length = {self.length!r}: L / l_ec must be finite and > 0")
        if int(self.n) != self.n or self.n < 8:
            raise ValueError(f"n = {self.n!r}: at least 8 grid intervals")

    @property
    def h(self) -> float:
        return self.length / 2 / self.n

    @property
    def x(self) -> np.ndarray:
        """The unknowns' points 0, h, ..., L/2 - h (w(L/2) = 0)."""
        return self.h * np.arange(self.n)


def _operator(strip: Strip, T: float):
    """The rows of w'''' + T w'' on the half strip (sparse): w even about 0
    (w' = w''' = 0), w = w' = 0 at L/2 (ghost points mirrored)."""
    import scipy.sparse as sp
    n, h = strip.n, strip.h
    rows, cols, vals = [], [], []

    def add(i, j, v):
        if j < 0:
            j = -j                       # even about x = 0
        if j == n:
            return                       # w(L/2) = 0
        if j > n:
            j = 2 * n - j                # w'(L/2) = 0: w_{n+1} = w_{n-1}
        rows.append(i)
        cols.append(j)
        vals.append(v)

    for i in range(n):
        for d, c in zip((-2, -1, 0, 1, 2), (1, -4, 6, -4, 1)):
            add(i, i + d, c / h ** 4)
        for d, c in zip((-1, 0, 1), (1, -2, 1)):
            add(i, i + d, T * c / h ** 2)
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def excess_length(strip: Strip, w) -> float:
    """int w'^2 / 2 over the whole strip (both halves; forward differences)."""
    full = np.append(np.asarray(w, dtype=float), 0.0)
    return float(np.sum(np.diff(full) ** 2) / strip.h)


def solve(strip: Strip, T: float, guess=None, tol: float = 1e-9):
    """The ruck at compression T on ``strip`` as a variational inequality
    (SNES vinewtonrsls, w_i >= 0 with the balance rows F = h^4 (K w + 1) >= 0,
    a positive row scale that keeps the entries O(1)).  Converged when the
    rows balance the weight to ``tol`` (||F|| <= tol h^4 n^(1/2)), or to the
    rounding floor of the fourth difference, 1e-13 max|w| / h^4, if larger.

    ``guess``: the starting deflection (default: the closed-form ruck).
    Returns (w at strip.x, the SNES's converged reason); raises RuntimeError
    when SNES diverges.
    """
    from petsc4py import PETSc
    K = _operator(strip, T) * strip.h ** 4
    n = strip.n
    load = strip.h ** 4
    w0 = ruck(T).w(strip.x) if guess is None else np.asarray(guess, dtype=float)
    x = PETSc.Vec().createSeq(n)
    x.setArray(w0)
    f = x.duplicate()
    lo, hi = x.duplicate(), x.duplicate()
    lo.set(0.0)
    hi.set(PETSc.INFINITY)
    A = PETSc.Mat().createAIJ(size=(n, n), csr=(K.indptr, K.indices, K.data))
    A.assemble()

    def fun(snes, X, F):
        F.setArray(K @ X.getArray(readonly=True) + load)

    snes = PETSc.SNES().create(comm=PETSc.COMM_SELF)
    snes.setType("vinewtonrsls")
    snes.setFunction(fun, f)
    snes.setJacobian(lambda snes, X, J, P: None, A, A)      # K: constant
    snes.setVariableBounds(lo, hi)
    snes.getKSP().setType("preonly")
    snes.getKSP().getPC().setType("lu")
    floor = max(tol, 1e-13 * float(np.abs(w0).max()) / strip.h ** 4)
    snes.setTolerances(rtol=1e-300, atol=floor * load * math.sqrt(n), max_it=200)
    snes.solve(None, x)
    reason = snes.getConvergedReason()
    w = x.getArray(readonly=True).copy()
    snes.destroy()
    A.destroy()
    if reason < 0:
        raise RuntimeError(f"SNES vinewtonrsls diverged at T = {T:g} (reason {reason})")
    _check_complementarity(strip, T, w)
    return w, reason


def _check_complementarity(strip: Strip, T: float, w, tol: float = 1e-6) -> None:
    """The discrete complementarity, checked on its own terms: every node
    either balances (|K w + 1| <= tol, the weight's units) or rests (w <= tol
    max w), and nowhere pulls (K w + 1 >= -tol); RuntimeError otherwise (e.g.
    a ruck narrower than the grid, kept as a guess)."""
    F = _operator(strip, T) @ w + 1.0
    top = max(float(w.max()), 1e-300)
    bad = (np.abs(F) > tol) & (w > tol * top)
    if np.any(bad) or F.min() < -tol or w.min() < 0:
        raise RuntimeError(
            f"T = {T:g}: the VI's answer is not a solution of the complementarity problem "
            f"on this grid ({int(bad.sum())} nodes neither balance nor rest, min reaction "
            f"{F.min():.1e}); a ruck narrower than a few grid spacings: raise n")


def numerical_fold(strip: Strip, s: float, bracket=None, xtol: float = 1e-10) -> tuple:
    """(T*, Delta*) of the grid: the minimum of Delta(T) = s T + int w'^2 / 2 over
    the rucks found by :func:`solve` (Brent on T within ``bracket``, default
    0.5 .. 2 times the closed-form T*)."""
    T_star, _ = fold(s)
    lo, hi = bracket if bracket is not None else (0.5 * T_star, 2 * T_star)

    def delta(T):
        w, _ = solve(strip, T)
        if w.max() <= 0:
            raise RuntimeError(f"T = {T:g}: the VI found the flat state, not a ruck")
        return s * T + excess_length(strip, w)

    r = optimize.minimize_scalar(delta, bounds=(lo, hi), method="bounded",
                                 options={"xatol": xtol * T_star})
    return float(r.x), float(r.fun)
