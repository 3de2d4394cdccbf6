"""The m-mode perturbation operator about an axisymmetric base state.

Perturb w = w0 + f(x) cos(m theta) and the Airy function chi = chi0 +
phi(x) cos(m theta).  With L_m = d^2/dx^2 + (1/x) d/dx - m^2/x^2 and, for an
axisymmetric function a(x) and g(x) cos(m theta), the linearised Monge-Ampere
bracket

    [a, g]_m = a'' (g'/x - m^2 g/x^2) + (a'/x) g'',

the two models are (docs/derivation.md section 4; dimensionless as in
basestates):

``paper`` (the paper's Eq. 29, stresses only; friction enters through the hoop
stress of the base state, Eq. 27)::

    L_m^2 f - sigma_rr f'' - sigma_tt (f'/x - m^2 f/x^2) = lambda f

``coupled`` (the full linearisation of the FvK equations, Eqs. 4-5: the
perturbed stress acts on the base curvature, the perturbed curvature on the
base stretching)::

    L_m^2 f - [chi0, f]_m - [W0, phi]_m = lambda f
    L_m^2 phi + 12 (1 - nu^2) [W0, f]_m = 0

with [chi0, f]_m = sigma_rr f'' + sigma_tt (f'/x - m^2 f/x^2).

Boundary conditions (derived in docs/derivation.md):

* f = f' = 0 at the detachment line x = X (the unilateral contact keeps f = 0
  beyond it; linearising W = W' = W'' = 0 on the displaced line
  R + dR cos(m theta) gives f = f' = 0 with f'' free) and at the indenter.
  A profile starting at x = 0 (a disk) gets regularity instead: f is
  continued to [-X, X] with the parity (-1)^m of x^m cos(m theta).
* phi is C^3 across both lines: (phi, phi', phi'', phi''') lies in the span
  of the admissible flat-region solutions of L_m^2 phi = 0, regular ones
  x^m, x^(m+2) inside the indenter, and outside either the decaying x^-m,
  x^(2-m) (A = inf) or the combinations of x^(+-m), x^(m+2), x^(2-m) with
  sigma_rr = sigma_rtheta = 0 at the edge x = A.  Two rows at each end.

Discretisation: f (and phi) on N Chebyshev points of the second kind of
[x_in, x_out]; the fourth-order equations collocated on the N - 4 first-kind
points after the Driscoll-Hale resampling; four boundary rows per field.  The
rows are scaled by (x / x_out)^2 (an exact row equivalence) so that a disk's
x = 0 enters through 1/x^2 at most (x^2 scaling measured best: x^4 lets the
polynomial x^(2-m) of m = 2 through, no scaling loses digits near x = 0).
The boundary rows and the phi block have no lambda: instead of leaving
infinitely many infinite eigenvalues in the pencil they are eliminated
exactly: f = Z y with Z a basis of the null space of the f boundary rows, and
phi by the Schur complement of its (invertible) block.  What remains is the
square pencil lhs y = lambda rhs y with rhs invertible, every eigenvalue
finite.  The unreduced pencil (K, M) with its singular M is kept too
(``Pencil.full``), for the shift-invert backends.

The azimuthal wavenumber m is a real parameter of the annulus operator: L_m,
the stress terms, the bracket and the phi span conditions x^(+-m), x^(m+2),
x^(2-m) are analytic in m, so d_w(m) is a smooth curve (its minimiser m_c,
:mod:`stability.neutral`).  Only a disk (x_in = 0) needs an integer m, for
the parity (-1)^m of its continuation to x < 0.  Every step below is also
holomorphic in m and in the base fields (complex input gives the complex-step
derivative of the pencil, :mod:`stability.sensitivity`): the two SVD null
spaces are continued holomorphically off the real axis (:func:`_null`).

Three steps, one function each: :func:`discretise` (the grid of one mode on
[x_in, x_out], or on [-x_out, x_out] for a disk), :func:`blocks` (the
collocated operators and boundary rows) and :func:`reduce` (the elimination);
:func:`assemble` chains them.  The :class:`Pencil` keeps its grid, so that a
mode and its resolution test are always read on the grid it was solved on.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg as sla

from basestates import chebyshev as cheb
from .settings import DEFAULTS, MIN_MODE, MODELS, N_MODE_MIN

__all__ = ["MODELS", "Pencil", "ModeGrid", "Blocks", "discretise", "blocks", "reduce",
           "assemble", "pencil", "mode_number"]


@lru_cache(maxsize=None)
def _ops(n: int):
    D = [cheb.diff(n, k) for k in range(5)]
    P = cheb.resample(n, n - 4)
    return D, [P @ d for d in D], cheb.first_kind(n - 4)


def _null(M):
    """Orthonormal null space of the full-row-rank M (scipy's SVD ``null_space``).

    For a complex-step argument M = M0 + i h M1 (h tiny) it returns the
    holomorphic continuation Z(M) = Z0 - M0^T (M M0^T)^(-1) M Z0 of the real
    basis Z0 = null_space(M0): M Z(M) = 0 and Z(M0) = Z0, so Im Z / h is a
    derivative of a valid null-space basis.  Only the span of a null space
    enters the pencil (the Schur complement Zp (bend Zp)^(-1) and the span rows
    are invariant under Z -> Z T), so the pencil's derivative is exact.
    """
    if not np.iscomplexobj(M):
        return sla.null_space(M)
    M0 = M.real
    Z0 = sla.null_space(M0)
    return Z0 - M0.T @ np.linalg.solve(M @ M0.T, M @ Z0)


def mode_number(m):
    """m as the operator stores it: an int when integral, else a float
    (complex only on the complex-step path of :mod:`stability.sensitivity`)."""
    if isinstance(m, (complex, np.complexfloating)):
        return complex(m)
    if isinstance(m, (int, np.integer)):
        return int(m)
    m = float(m)
    return int(m) if m.is_integer() else m


@lru_cache(maxsize=None)
def _clamped_basis(n):
    """Orthonormal basis of {f : f = f' = 0 at both ends}; row scaling by the map
    factor c does not change this null space, so it depends on n alone."""
    D = _ops(n)[0]
    return sla.null_space(np.array([D[0][-1], D[1][-1], D[0][0], D[1][0]]))


# ----------------------------------------------------------------- grid ----

@dataclass(frozen=True, eq=False)
class ModeGrid:
    """The collocation grid of one mode.

    Attributes
    ----------
    m, N : the mode (int, or a real float on an annulus) and its Chebyshev count
    disk : the profile starts at x = 0; the grid then spans [-x_out, x_out]
        with ``n`` = 2N points and f has the parity (-1)^m
    n : points of the grid actually used (N, or 2N for a disk)
    lo, x_out : its ends;  c = 2 / (x_out - lo), the map factor d/dx = c d/ds
    D : d^k/ds^k on the n nodes, k = 0..4
    PD : the same resampled to the collocation points
    xp : collocation points (x > 0 only for a disk);  xn : the n nodes
    S : n x N map from the reported unknowns (the nodes with x >= 0) to the grid
    report : indices of the reported nodes in the grid
    extra : 1 for a disk with m = 2 (f(0) = 0 excludes x^(2-m) = 1), else 0
    """

    m: float
    N: int
    disk: bool
    n: int
    lo: float
    x_out: float
    c: float
    D: list
    PD: list
    xp: np.ndarray
    xn: np.ndarray
    S: np.ndarray
    report: np.ndarray
    extra: int

    @property
    def x(self) -> np.ndarray:
        """The reported nodes (x >= 0)."""
        return self.xn[self.report]

    def weights(self) -> np.ndarray:
        """The exact row scaling (x / x_out)^2 at the collocation points."""
        return (self.xp / self.x_out) ** 2


def discretise(x_in: float, x_out: float, m: int, N: int) -> ModeGrid:
    """The grid of mode m on [x_in, x_out] with N Chebyshev points.

    A disk (x_in = 0): the mode f(x) cos(m theta) continues to x < 0 with the
    parity (-1)^m, which is its regularity at the centre.  The grid is then
    [-x_out, x_out] with 2N points, collocated on the positive first-kind
    points only.  For m = 2 the singular solution x^(2 - m) = 1 is itself an
    even polynomial: it is excluded with f(0) = 0, on one collocation point
    fewer.  On an annulus m may be any real number (the operator is analytic
    in m); a disk needs an integer.
    """
    m = mode_number(m)
    if x_in <= 0.0 and not isinstance(m, int):
        raise ValueError(f"m = {m}: a disk (x_in = 0) needs an integer m (the parity "
                         "(-1)^m of its continuation to x < 0)")
    if x_in > 0.0:
        D, PD, sp = _ops(N)
        lo, S, report, extra, n = x_in, np.eye(N), np.arange(N), 0, N
    else:
        n = 2 * N
        extra = 1 if m == 2 else 0
        D = _ops(n)[0]
        Pc = cheb.resample(n, n - 4 - 2 * extra)
        sp = cheb.first_kind(n - 4 - 2 * extra)
        keep = sp > 0
        PD = [(Pc @ d)[keep] for d in D]
        sp = sp[keep]
        lo = -x_out
        report = np.arange(N, n)
        S = np.zeros((n, N))
        S[report, np.arange(N)] = 1.0
        S[n - 1 - report, np.arange(N)] = (-1.0) ** m
    c = 2.0 / (x_out - lo)
    return ModeGrid(m=m, N=int(N), disk=x_in <= 0.0, n=n, lo=lo, x_out=x_out, c=c, D=D,
                    PD=PD, xp=cheb.to_interval(sp, lo, x_out),
                    xn=cheb.to_interval(cheb.nodes(n), lo, x_out), S=S, report=report,
                    extra=extra)


# --------------------------------------------------------------- blocks ----

def _bilaplacian(m, x, PD, c):
    """Rows of L_m^2 at the points x (PD[k] = resampled d^k/ds^k)."""
    mm = m * m
    return (c ** 4 * PD[4] + (2.0 / x)[:, None] * c ** 3 * PD[3]
            - ((1 + 2 * mm) / x ** 2)[:, None] * c ** 2 * PD[2]
            + ((1 + 2 * mm) / x ** 3)[:, None] * c * PD[1]
            + ((mm * mm - 4 * mm) / x ** 4)[:, None] * PD[0])


def _bracket(m, x, PD, c, a2, a1_over_x):
    """Rows of [a, g]_m = a'' (g'/x - m^2 g/x^2) + (a'/x) g''."""
    return (a2[:, None] * (c * PD[1] / x[:, None] - (m * m / x ** 2)[:, None] * PD[0])
            + a1_over_x[:, None] * c ** 2 * PD[2])


def _end_rows(D, c, end):
    """Rows of g and its first three x-derivatives at end = 0 (x_in) or -1 (x_out)."""
    return np.array([c ** k * D[k][end] for k in range(4)])


def _span_rows(basis_vals):
    """Two rows whose null space is the span of the columns of the 4 x 2 matrix."""
    return _null(basis_vals.T).T


def _power_derivs(p, x):
    """g and its first three derivatives for g = (x / x)^p at x, i.e. g(x) = 1."""
    return np.array([1.0, p / x, p * (p - 1) / x ** 2, p * (p - 1) * (p - 2) / x ** 3])


def _phi_outer_rows(m, X, A):
    """Two rows: the value and first three derivatives of phi at X lie in the
    span of the admissible outer solutions.

    A = inf: the decaying x^-m, x^(2-m).  Finite A: the combinations of
    x^m, x^-m, x^(m+2), x^(2-m) with phi(A) = phi'(A) = 0 (sigma_rr =
    sigma_rtheta = 0 at the free edge, m >= 2).  The powers are normalised at
    A, (x / A)^p, so that the edge conditions are well conditioned for any
    A / X; where the edge's weight (X / A)^(2m - 2) is below rounding
    (< e^-40) the rows are those of A = inf (no overflow for huge A).
    """
    if math.isinf(A) or (2 * np.real(m) - 2) * math.log(A / np.real(X)) > 40.0:
        V = np.column_stack([_power_derivs(-m, X), _power_derivs(2 - m, X)])
        return _span_rows(V)
    powers = [m, -m, m + 2, 2 - m]
    H = np.array([[1.0] * 4, powers])                    # g(A) = 0, A g'(A) = 0
    scale = np.array([(X / A) ** p for p in powers])     # (x / A)^p at x = X
    V = (np.column_stack([_power_derivs(p, X) for p in powers]) * scale) @ _null(H)
    return _span_rows(V / np.linalg.norm(V.real, axis=0))   # a constant on the complex step


def _phi_stuck_rows(m, X, x_star, nu):
    """Two rows for partial slip: phi in the sliding annulus X < x < x* is the
    combination of x^m, x^-m, x^(m+2), x^(2-m) whose in-plane displacement
    vanishes at the stuck front x* (an infinitesimal traction stays below the
    static limit: the stuck zone does not move), docs/derivation.md section 4.

    For phi = x^p cos(m theta) (plane stress, E = 1): u_r = U_p x^(p-1) cos,
    u_theta = V_p x^(p-1) sin with U_p = [(p - m^2) - nu p (p - 1)] / (p - 1)
    and V_p = [p (p - 1) - nu (p - m^2) - U_p] / m (from the radial and hoop
    strains; the shear strain then agrees, checked in the tests).  Powers are
    normalised at x* as in :func:`_phi_outer_rows`; a front so far out that
    its weight is below rounding gives the rows of an infinite sheet.
    """
    if (2 * np.real(m) - 2) * math.log(np.real(x_star) / np.real(X)) > 40.0:
        return _phi_outer_rows(m, X, math.inf)
    powers = [m, -m, m + 2, 2 - m]
    U = [((p - m * m) - nu * p * (p - 1)) / (p - 1) for p in powers]
    V = [(p * (p - 1) - nu * (p - m * m) - u) / m for p, u in zip(powers, U)]
    H = np.array([U, V])                                  # u_r(x*) = u_theta(x*) = 0
    scale = np.array([(X / x_star) ** p for p in powers])
    B = (np.column_stack([_power_derivs(p, X) for p in powers]) * scale) @ _null(H)
    return _span_rows(B / np.linalg.norm(B.real, axis=0))


def _phi_inner_rows(m, x0):
    return _span_rows(np.column_stack([_power_derivs(m, x0), _power_derivs(m + 2, x0)]))


def line_jumps(m, X, friction, nu) -> np.ndarray:
    """The jumps (lifted - flat) of phi and its first three derivatives at X
    per unit displacement dR of the detachment line, R = X + dR cos(m theta),
    when the contact region slides against the friction f (docs/derivation.md
    section 4):

        (f X^2 / (m^2 - 1), f X / (m^2 - 1), -nu f, -(1 - nu) f / X).

    The friction's potential V = -f r acts where the sheet rests, so the base
    state's Airy function is not C^3 across the line (its jumps J0..J3 of
    :mod:`postbuckling.friction`); moving the line by dR cos(m theta) changes
    those jumps by dJ_j and carries the base state's jump of the next
    derivative: [phi^(j)] = dJ_j - [Phi0^(j+1)] dR.  Zero without friction.
    """
    mm = m * m
    return friction * np.array([X * X / (mm - 1), X / (mm - 1), -nu, -(1 - nu) / X])


@dataclass(frozen=True, eq=False)
class Blocks:
    """The collocated operators of one mode (rows scaled by (x / x_out)^2).

    lhs_f, rhs_f : the f equation's two sides (lambda form: L_m^2 - stress and
        the mass rows; load-multiplier form: L_m^2 and the stress rows)
    Cf, Zf : f boundary rows and an orthonormal basis of their null space
        (on the grid's n nodes: Zf is n x (N - 4))
    coupled model only (else None): brW, the rows of [W0, .]_m; bend, those of
    L_m^2 (for phi); Cp, Zp, phi's span rows at both ends and their null
    space; kappa = 12 (1 - nu^2); Cpf, the same rows' dependence on f (the
    moving line's friction jumps, :func:`line_jumps`; None without friction):
    Cp phi + Cpf f = 0
    """

    lhs_f: np.ndarray
    rhs_f: np.ndarray
    Cf: np.ndarray
    Zf: np.ndarray
    brW: np.ndarray | None = None
    bend: np.ndarray | None = None
    Cp: np.ndarray | None = None
    Zp: np.ndarray | None = None
    kappa: float | None = None
    Cpf: np.ndarray | None = None


def blocks(grid: ModeGrid, base, model: str, A: float, load_multiplier: bool = False) -> Blocks:
    """Collocate the model's equations about ``base`` (a BaseFields) on ``grid``."""
    m, c, PD, D, xp = grid.m, grid.c, grid.PD, grid.D, grid.xp
    w = grid.weights()[:, None]
    fld = base.sample(xp)
    bend = w * _bilaplacian(m, xp, PD, c)
    stress = w * (fld["sigma_rr"][:, None] * c ** 2 * PD[2]
                  + fld["sigma_tt"][:, None] * (c * PD[1] / xp[:, None]
                                                - (m * m / xp ** 2)[:, None] * PD[0]))
    lhs_f, rhs_f = (bend, stress) if load_multiplier else (bend - stress, w * PD[0])
    if grid.disk:
        rows = [D[0][-1], c * D[1][-1]] + ([cheb.interp(grid.n, [0.0])[0]] if grid.extra else [])
        Cf = np.array(rows)
        Zf = grid.S @ sla.null_space(Cf @ grid.S)
    else:
        Cf = np.array([D[0][-1], c * D[1][-1], D[0][0], c * D[1][0]])
        Zf = _clamped_basis(grid.N)
    if model == "paper":
        return Blocks(lhs_f, rhs_f, Cf, Zf)
    if fld["slope"] is None or fld["curvature"] is None:
        raise ValueError("the coupled model needs the base slope and curvature")
    if base.nu is None:
        raise ValueError("the coupled model needs nu: give Profile(..., nu=...)")
    brW = w * _bracket(m, xp, PD, c, fld["curvature"], fld["slope"] / xp)
    front = getattr(base, "slip_front", math.inf)
    outer = (_phi_outer_rows(m, base.x_out, A) if np.isinf(np.real(front))
             else _phi_stuck_rows(m, base.x_out, front, base.nu))
    Cp = np.vstack([_phi_inner_rows(m, base.x_in) @ _end_rows(D, c, 0),
                    outer @ _end_rows(D, c, -1)])
    fr = getattr(base, "friction", 0.0)
    Cpf = None
    if fr:
        # the line moves by dR = f''(X) / reaction (f''(X) = -W0'''(X) dR), and
        # phi's flat-side jets at X are the lifted side's minus the jumps
        dR = c ** 2 * D[2][-1] / base.line_reaction
        jump = outer @ line_jumps(m, base.x_out, fr, base.nu)
        Cpf = np.vstack([np.zeros((2, grid.n)), -jump[:, None] * dR[None, :]])
    return Blocks(lhs_f, rhs_f, Cf, Zf, brW=brW, bend=bend, Cp=Cp, Zp=_null(Cp),
                  kappa=12.0 * (1.0 - base.nu ** 2), Cpf=Cpf)


# --------------------------------------------------------------- reduce ----

@dataclass(frozen=True, eq=False)
class Pencil:
    """The reduced generalised eigenproblem lhs y = lambda rhs y of one mode m.

    Attributes
    ----------
    lhs, rhs : (N - 4) x (N - 4) arrays, rhs invertible
    Z : n x (N - 4) array, f = Z y on the grid's nodes
    Phi : N x (N - 4) array or None, phi = Phi y (coupled model)
    K, M : unreduced matrices with the boundary rows (M singular), acting on
        the reported unknowns; None unless assembled with ``full=True``
    m, model, N, grid (m an int, or a float for a non-integer wavenumber)
    """

    lhs: np.ndarray
    rhs: np.ndarray
    Z: np.ndarray
    Phi: np.ndarray | None
    K: np.ndarray | None
    M: np.ndarray | None
    m: float
    model: str
    N: int
    grid: ModeGrid

    @property
    def x(self) -> np.ndarray:
        """The nodes on which :meth:`mode` reports f (x >= 0)."""
        return self.grid.x

    def _scaled(self, y):
        f = self.Z @ y
        k = np.argmax(np.abs(f))
        scale = f[k] if f[k] != 0 else 1.0
        return f / scale, scale

    def mode(self, y) -> tuple[np.ndarray, np.ndarray | None]:
        """(f, phi) on the reported nodes for a reduced eigenvector y, max|f| = 1."""
        f, scale = self._scaled(y)
        phi = None if self.Phi is None else np.real_if_close((self.Phi @ y) / scale)
        return np.real_if_close(f[self.grid.report]), phi

    def tail(self, y) -> float:
        """Chebyshev tail of f = Z y on the whole grid it was solved on (for a
        disk: both halves), the resolution test of :mod:`stability.spectrum`."""
        return cheb.tail(np.real(self._scaled(y)[0]))

    @property
    def full(self) -> tuple[np.ndarray, np.ndarray]:
        """The unreduced pencil (K, M); needs ``assemble(..., full=True)``."""
        if self.K is None:
            raise ValueError("the unreduced pencil was not built: assemble(..., full=True)")
        return self.K, self.M


def reduce(grid: ModeGrid, b: Blocks, model: str, full: bool = False) -> Pencil:
    """Eliminate the boundary rows (f = Zf y) and phi (Schur complement)."""
    N, n = grid.N, grid.n
    nb = b.Cf.shape[0]
    if model == "paper":
        K = M = None
        if full:
            K = np.vstack([b.lhs_f, b.Cf]) @ grid.S
            M = np.vstack([b.rhs_f, np.zeros((nb, n))]) @ grid.S
        return Pencil(b.lhs_f @ b.Zf, b.rhs_f @ b.Zf, b.Zf, None, K, M, grid.m, model, N, grid)
    # phi = T y - Zp z: T y satisfies the phi rows (Cp T = -Cpf Zf; T = 0
    # without friction), z = G y solves phi's equation
    rhs_phi = b.kappa * b.brW @ b.Zf
    T = 0.0
    if b.Cpf is not None:
        T = -b.Cp.T @ np.linalg.solve(b.Cp @ b.Cp.T, b.Cpf @ b.Zf)     # holomorphic
        rhs_phi = rhs_phi + b.bend @ T
    G = np.linalg.solve(b.bend @ b.Zp, rhs_phi)
    Phi = T - b.Zp @ G
    lhs = b.lhs_f @ b.Zf - b.brW @ Phi
    K = M = None
    if full:
        K = np.block([[b.lhs_f, -b.brW],
                      [b.Cf, np.zeros((nb, N))],
                      [b.kappa * b.brW, b.bend],
                      [np.zeros((4, N)) if b.Cpf is None else b.Cpf, b.Cp]])
        M = np.block([[b.rhs_f, np.zeros((N - 4, N))],
                      [np.zeros((nb + N - 4 + 4, 2 * N))]])
    return Pencil(lhs, b.rhs_f @ b.Zf, b.Zf, Phi, K, M, grid.m, model, N, grid)


# ------------------------------------------------------------- assemble ----

def _check(m, model, N, disk):
    real = isinstance(m, (int, float, np.integer, np.floating)) and math.isfinite(m)
    if isinstance(m, (bool, np.bool_)) or not (real and m >= 0):
        raise ValueError(f"m = {m}: the azimuthal wavenumber must be a real number >= 0 "
                         "(an integer on a disk)")
    if disk and not float(m).is_integer():
        raise ValueError(f"m = {m}: a disk (x_in = 0) needs an integer m (the parity "
                         "(-1)^m of its continuation to x < 0)")
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: choose one of {MODELS}")
    if m < MIN_MODE[model]:
        raise ValueError(f"m = {m}: the {model} model needs m >= {MIN_MODE[model]} (m = 0, 1 "
                         "carry rigid in-plane gauges of phi); use model='paper'")
    if not (isinstance(N, (int, np.integer)) and N >= N_MODE_MIN):
        raise ValueError(f"N = {N}: the fourth-order operator with 4 boundary rows per "
                         f"field needs N >= {N_MODE_MIN}")


def pencil(base, m, model: str, N: int, A: float | None = None,
           load_multiplier: bool = False, full: bool = False) -> Pencil:
    """:func:`assemble` without the argument checks: the three steps for a
    checked (or complex-step) m and base (:mod:`stability.sensitivity`)."""
    grid = discretise(base.x_in, base.x_out, m, int(N))
    b = blocks(grid, base, model, base.A if A is None else A, load_multiplier)
    return reduce(grid, b, model, full)


def assemble(base, m: float, model: str = DEFAULTS.model, N: int = DEFAULTS.N,
             A: float | None = None, load_multiplier: bool = False,
             full: bool = False) -> Pencil:
    """Assemble the m-mode pencil about ``base``.

    Parameters
    ----------
    base : :class:`stability.profile.BaseFields`
        A basestates.BaseState or a stability.Profile.
    m : azimuthal wavenumber, a real number >= 0 (>= 2 for ``coupled``; an
        integer on a disk): the operator is analytic in m (section 4 of
        docs/derivation.md)
    model : 'paper' (Eq. 29) or 'coupled' (full linearisation)
    N : Chebyshev points for f (and phi)
    A : sheet radius over l_g for the phi outer condition (coupled model);
        defaults to ``base.A``; not used when the base state slips partially
        (``base.slip_front`` finite: phi's displacement vanishes at the front).
    load_multiplier : if True assemble bending = Lambda x stress instead:
        lhs is the bending (plus membrane) operator and rhs the stress operator.
    full : also build the unreduced pencil (K, M) with its boundary rows
        (``Pencil.full``; for the shift-invert backends and checks).
    """
    _check(m, model, N, base.x_in <= 0.0)
    if model == "coupled" and base.x_in <= 0.0:
        raise ValueError("the coupled model needs x_in > 0 (an indenter)")
    return pencil(base, mode_number(m), model, N, A, load_multiplier, full)
