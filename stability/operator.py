"""The m-mode perturbation operator about an axisymmetric base state.

Perturb w = w0 + f(x) cos(m theta) and the Airy function chi = chi0 +
phi(x) cos(m theta).  With L_m = d^2/dx^2 + (1/x) d/dx - m^2/x^2 and, for an
axisymmetric function a(x) and g(x) cos(m theta), the linearised Monge-Ampere
bracket

    [a, g]_m = a'' (g'/x - m^2 g/x^2) + (a'/x) g'',

the two models are (physics.md section 4; dimensionless as in basestates):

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
polynomial x^(2-m) of m = 2 through, no scaling loses digits near x = 0).  The boundary rows and the phi block have
no lambda: instead of leaving infinitely many infinite eigenvalues in the
pencil they are eliminated exactly: f = Z y with Z a basis of the null space of
the f boundary rows, and phi by the Schur complement of its (invertible) block.
What remains is the square pencil A y = lambda B y with B invertible, every
eigenvalue finite.  The unreduced sparse pencil (K, M) with its singular M is
kept too (``Pencil.full``), for the shift-invert backends.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg as sla

from basestates import chebyshev as cheb
from .profile import fields_of

__all__ = ["MODELS", "DEFAULT_MODEL", "Pencil", "assemble", "MIN_N"]

MODELS = ("paper", "coupled")
#: the model shown to be right (docs/derivation.md) and used by default
DEFAULT_MODEL = "coupled"
MIN_N = 10


@lru_cache(maxsize=None)
def _ops(n: int):
    D = [cheb.diff(n, k) for k in range(5)]
    P = cheb.resample(n, n - 4)
    return D, P, [P @ d for d in D], cheb.first_kind(n - 4)


@dataclass(frozen=True, eq=False)
class Pencil:
    """The reduced generalised eigenproblem A y = lambda B y of one mode m.

    Attributes
    ----------
    A, B : (N - 4) x (N - 4) arrays, B invertible
    Z : N x (N - 4) array, f = Z y on the nodes ``x``
    Phi : N x (N - 4) array or None, phi = Phi y (coupled model)
    K, M : unreduced (2N or N square) matrices with the boundary rows (M singular),
           None unless assembled with ``full=True``
    m, model, N, x
    """

    A: np.ndarray
    B: np.ndarray
    Z: np.ndarray
    Phi: np.ndarray | None
    K: np.ndarray
    M: np.ndarray
    m: int
    model: str
    N: int
    x: np.ndarray

    def mode(self, y) -> tuple[np.ndarray, np.ndarray | None]:
        """(f, phi) on the nodes for a reduced eigenvector y, scaled to max|f| = 1."""
        f = self.Z @ y
        k = np.argmax(np.abs(f))
        scale = f[k] if f[k] != 0 else 1.0
        phi = None if self.Phi is None else (self.Phi @ y) / scale
        return np.real_if_close(f / scale), None if phi is None else np.real_if_close(phi)

    @property
    def full(self) -> tuple[np.ndarray, np.ndarray]:
        """The unreduced pencil (K, M); needs ``assemble(..., full=True)``."""
        if self.K is None:
            raise ValueError("the unreduced pencil was not built: assemble(..., full=True)")
        return self.K, self.M


def _check(m, model, n):
    if not (isinstance(m, (int, np.integer)) and m >= 0):
        raise ValueError(f"m = {m}: the azimuthal wavenumber must be an integer >= 0")
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: choose one of {MODELS}")
    if model == "coupled" and m < 2:
        raise ValueError(f"m = {m}: the coupled model needs m >= 2 (m = 0, 1 carry rigid "
                         "in-plane gauges of phi); use model='paper'")
    if not (isinstance(n, (int, np.integer)) and n >= MIN_N):
        raise ValueError(f"N = {n}: the fourth-order operator with 4 boundary rows per "
                         f"field needs N >= {MIN_N}")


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
    """(g, g', g'', g''') rows at end = 0 (x_in) or -1 (x_out)."""
    return np.array([c ** k * D[k][end] for k in range(4)])


def _span_rows(basis_vals):
    """Two rows whose null space is the span of the columns of the 4 x 2 matrix."""
    return sla.null_space(basis_vals.T).T


def _power_derivs(p, x):
    """(g, g', g'', g''') of g = (x / x)^p at x, i.e. normalised to g(x) = 1."""
    return np.array([1.0, p / x, p * (p - 1) / x ** 2, p * (p - 1) * (p - 2) / x ** 3])


def _phi_outer_rows(m, X, A):
    if math.isinf(A):
        V = np.column_stack([_power_derivs(-m, X), _power_derivs(2 - m, X)])
    else:
        powers = [m, -m, m + 2, 2 - m]
        r = A / X
        # g(A) = 0 and g'(A) = 0 (sigma_rr = sigma_rtheta = 0 at the free edge, m >= 2)
        H = np.array([[r ** p for p in powers], [p * r ** (p - 1) for p in powers]])
        Cmb = sla.null_space(H)
        V = np.column_stack([_power_derivs(p, X) for p in powers]) @ Cmb
    return _span_rows(V)


def _phi_inner_rows(m, x0):
    V = np.column_stack([_power_derivs(m, x0), _power_derivs(m + 2, x0)])
    return _span_rows(V)


@lru_cache(maxsize=None)
def _clamped_basis(n):
    """Orthonormal basis of {f : f = f' = 0 at both ends}; row scaling by the map
    factor c does not change this null space, so it depends on n alone."""
    D = _ops(n)[0]
    return sla.null_space(_f_rows(0, D, 1.0, 1.0))


def _f_rows(m, D, c, x_in):
    """f = f' = 0 at the detachment line (end -1) and at the indenter (end 0)."""
    return np.array([D[0][-1], c * D[1][-1], D[0][0], c * D[1][0]])


def assemble(base, m: int, model: str = DEFAULT_MODEL, N: int = 48, A: float | None = None,
             load_multiplier: bool = False, full: bool = False) -> Pencil:
    """Assemble the m-mode pencil about ``base`` (a BaseState or a Profile).

    Parameters
    ----------
    base : basestates.BaseState or stability.Profile
    m : int, azimuthal wavenumber (>= 0; >= 2 for ``coupled``)
    model : 'paper' or 'coupled'
    N : Chebyshev points for f (and phi)
    A : sheet radius over l_g for the phi outer condition (coupled model);
        defaults to the base state's, or inf for a Profile.
    load_multiplier : if True assemble bending = Lambda x stress instead:
        A is the bending (plus membrane) operator and B the stress operator.
    full : also build the unreduced pencil (K, M) with its boundary rows
        (``Pencil.full``; for the shift-invert backends and checks).
    """
    _check(m, model, N)
    F = fields_of(base)
    x_in, x_out = F.x_in, F.x_out
    if A is None:
        A = getattr(getattr(base, "problem", None), "A", math.inf)
    disk = x_in <= 0.0
    if disk:
        if model == "coupled":
            raise ValueError("the coupled model needs x_in > 0 (an indenter)")
        # A disk: the mode f(x) cos(m theta) continues to x < 0 with the parity
        # (-1)^m, which is its regularity at the centre.  Work on [-x_out, x_out]
        # with 2N points, collocate on the positive first-kind points only.
        # For m = 2 the singular solution x^(2 - m) = 1 is itself an even
        # polynomial: exclude it with f(0) = 0 and collocate on one point fewer.
        n_full = 2 * N
        extra = 1 if m == 2 else 0
        D, _, _, _ = _ops(n_full)
        Pc = cheb.resample(n_full, n_full - 4 - 2 * extra)
        sp = cheb.first_kind(n_full - 4 - 2 * extra)
        keep = sp > 0
        PD = [(Pc @ d)[keep] for d in D]
        sp = sp[keep]
        lo = -x_out
        half = np.arange(N, n_full)
        S = np.zeros((n_full, N))
        S[half, np.arange(N)] = 1.0
        S[n_full - 1 - half, np.arange(N)] = (-1.0) ** m
    else:
        n_full = N
        D, P, PD, sp = _ops(N)
        lo = x_in
        S = np.eye(N)
    c = 2.0 / (x_out - lo)
    xp = cheb.to_interval(sp, lo, x_out)
    xn = cheb.to_interval(cheb.nodes(n_full), lo, x_out)
    w = (xp / x_out) ** 2                               # exact row scaling
    fld = F.sample(xp)
    bend = w[:, None] * _bilaplacian(m, xp, PD, c)
    stress = w[:, None] * (fld["sigma_rr"][:, None] * c ** 2 * PD[2]
                           + fld["sigma_tt"][:, None] * (c * PD[1] / xp[:, None]
                                                         - (m * m / xp ** 2)[:, None] * PD[0]))
    mass = w[:, None] * PD[0]
    if disk:
        Cf = np.array([D[0][-1], c * D[1][-1]] + ([cheb.interp(n_full, [0.0])[0]] if extra else []))
        Zf = S @ sla.null_space(Cf @ S)
    else:
        Cf = _f_rows(m, D, c, x_in)
        Zf = _clamped_basis(N)
    nb = Cf.shape[0]
    if model == "paper":
        lhs, rhs = (bend, stress) if load_multiplier else (bend - stress, mass)
        Ared, Bred = lhs @ Zf, rhs @ Zf
        K = M = None
        if full:
            K = np.vstack([lhs, Cf])
            M = np.vstack([rhs, np.zeros((nb, n_full))])
        if disk:                                        # report the half x >= 0
            Zf, xn = Zf[half], xn[half]
            if full:
                K, M = K @ S, M @ S
        return Pencil(Ared, Bred, Zf, None, K, M, int(m), model, N, xn)

    if fld["slope"] is None or fld["curvature"] is None:
        raise ValueError("the coupled model needs the base slope and curvature")
    nu = F.nu
    if nu is None:
        raise ValueError("the coupled model needs nu: give Profile(..., nu=...)")
    kappa = 12.0 * (1.0 - nu ** 2)
    brW = w[:, None] * _bracket(m, xp, PD, c, fld["curvature"], fld["slope"] / xp)
    Cp = np.vstack([_phi_inner_rows(m, x_in) @ _end_rows(D, c, 0),
                    _phi_outer_rows(m, x_out, A) @ _end_rows(D, c, -1)])
    Zp = sla.null_space(Cp)
    Aff = (bend - stress) @ Zf if not load_multiplier else bend @ Zf
    Afp = -brW @ Zp
    App = bend @ Zp
    Apf = kappa * brW @ Zf
    G = np.linalg.solve(App, Apf)                       # phi-coordinates z = -G y
    Ared = Aff - Afp @ G
    Bred = (stress if load_multiplier else mass) @ Zf
    Phi = -Zp @ G
    if not full:
        return Pencil(Ared, Bred, Zf, Phi, None, None, int(m), model, N, xn)
    zero = np.zeros((N - 4, N))
    K = np.block([[bend - stress if not load_multiplier else bend, -brW],
                  [Cf, np.zeros((nb, N))],
                  [kappa * brW, bend],
                  [np.zeros((4, N)), Cp]])
    M = np.block([[stress if load_multiplier else mass, zero],
                  [np.zeros((nb + N - 4 + 4, 2 * N))]])
    return Pencil(Ared, Bred, Zf, Phi, K, M, int(m), model, N, xn)
