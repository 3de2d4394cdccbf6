"""Dense LU factors, optionally after row and column equilibration,
Broyden's rank-one updates on them, the factors of a bordered matrix from
its block's, and GMRES preconditioned by factors of a nearby matrix.

Collocation matrices mix rows of fourth derivatives with boundary rows and
unknowns of very different size (the 2-D FvK rows and the Airy unknowns
differ by ten orders of magnitude); scaling each row, then each column, by
the inverse of its largest entry before the LU gains four to five orders of
condition number.  The factors are kept so that the Newton corrector's last
Jacobian also gives the tangent (one more solve, no refactorisation).

A large dense Jacobian costs its assembly and its LU (n^3 / 3 flops: 35 s at
n = 12560 on one core) at every fresh Newton step, while the Jacobian of a
path changes slowly from state to state.  :func:`preconditioned_solve`
solves with the current Jacobian applied as a product only (a directional
derivative), by GMRES on the system preconditioned by the LU of an earlier
Jacobian; measured on the 2-D FvK solver's states half a lift apart, the
preconditioned residual falls to 1e-10 in about 7 iterations.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

__all__ = ["Factors", "Broyden", "Bordered", "SingularMatrix", "preconditioned_solve"]


class SingularMatrix(np.linalg.LinAlgError):
    """The matrix is singular to working precision (a zero or non-finite pivot)."""


@dataclass(frozen=True)
class Factors:
    """LU factors of ``D_r A D_c`` with the diagonal scalings ``r`` and ``c``.

    Solves ``A x = b`` as ``x = D_c (D_r A D_c)^(-1) D_r b``.
    """

    lu: tuple
    r: np.ndarray
    c: np.ndarray

    @classmethod
    def of(cls, A: np.ndarray, equilibrate: bool = True, overwrite: bool = False) -> "Factors":
        """Factor ``A`` (after equilibration unless ``equilibrate`` is False).

        The scaled matrix is built once, in Fortran order, and LAPACK
        factors it in place (one copy of A, not three).  ``overwrite``: A
        itself may be scaled and factored when it is already a Fortran-ordered
        float or complex array (the caller no longer needs it).

        Raises :class:`SingularMatrix` on a zero row or column, a zero or a
        non-finite pivot.
        """
        A = np.asarray(A)
        dtype = np.result_type(A.dtype, float)                        # real or complex
        n = A.shape[0]
        if not np.all(np.isfinite(A)):
            raise SingularMatrix("a non-finite entry")
        if overwrite and A.dtype == dtype and A.flags.f_contiguous:
            As = A
        else:
            As = np.empty(A.shape, dtype=dtype, order="F")
            As[...] = A
        if equilibrate:
            with np.errstate(divide="ignore"):
                r = 1.0 / np.abs(As).max(axis=1)
                if not np.all(np.isfinite(r)):
                    raise SingularMatrix("a zero row")
                As *= r[:, None]
                c = 1.0 / np.abs(As).max(axis=0)
            if not np.all(np.isfinite(c)):
                raise SingularMatrix("a zero column")
            As *= c[None, :]
        else:
            r = c = np.ones(n)
        try:
            lu = sla.lu_factor(As, overwrite_a=True, check_finite=False)
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise SingularMatrix(str(exc)) from exc
        pivots = np.diag(lu[0])
        if not np.all(np.isfinite(lu[0])) or np.any(pivots == 0.0):
            raise SingularMatrix("a zero or non-finite pivot")
        return cls(lu, r, c)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``x`` with ``A x = b``.  A complex ``b`` against real factors is
        solved as its real and imaginary parts, side by side (LAPACK would
        otherwise take the factors to complex on every call)."""
        b = np.asarray(b)
        if np.iscomplexobj(b) and not np.iscomplexobj(self.lu[0]):
            flat = b.reshape(len(b), -1)
            k = flat.shape[1]
            x = self.solve(np.hstack([flat.real, flat.imag]))
            return (x[:, :k] + 1j * x[:, k:]).reshape(b.shape)
        b = b.astype(np.result_type(b.dtype, float), copy=False)
        scale = self.r if b.ndim == 1 else self.r[:, None]
        x = sla.lu_solve(self.lu, scale * b, check_finite=False)
        return (self.c if b.ndim == 1 else self.c[:, None]) * x

    def slogdet(self) -> tuple:
        """(sign, log |det A|) of the factored matrix (real A), from the
        pivots: det A = det(D_r A D_c) / (prod r prod c), the scalings > 0."""
        lu, piv = self.lu
        u = np.diag(lu)
        swaps = int(np.count_nonzero(piv != np.arange(len(piv))))
        sign = float(np.prod(np.sign(u))) * (-1.0) ** swaps
        return sign, float(np.log(np.abs(u)).sum() - np.log(self.r).sum() - np.log(self.c).sum())


@dataclass(frozen=True)
class Broyden:
    """The LU factors of a Jacobian B_0 with Broyden's rank-one updates: the
    inverse of B_k = B_(k-1) + (y_k - B_(k-1) s_k) w_k^T / (w_k . s_k),
    applied by Sherman and Morrison,

        H_k v = H_(k-1) v + c_k (w_k . H_(k-1) v) / d_k,
        c_k = s_k - H_(k-1) y_k,   d_k = w_k . H_(k-1) y_k,

    for the steps s_k and the residual changes y_k = F(x + s_k) - F(x)
    (Broyden's "good" update with the weight w_k, e.g. s_k scaled by the
    unknowns' size).  B_k agrees with the secant y_k on s_k: where the factors'
    error along a direction is as large as the step (a near-null mode whose
    Jacobian carries rounding of its size), one secant corrects it.
    """
    factors: Factors
    updates: tuple = ()                 # ((c_k, w_k, d_k), ...)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``H_k b``."""
        z = self.factors.solve(b)
        for c, w, d in self.updates:
            z = z + c * ((w @ z) / d)
        return z

    def updated(self, s, y, w) -> "Broyden":
        """These factors with one more update (s, y, w); themselves when the
        update is singular (|d| below 1e-12 |w . s|, or not finite)."""
        Hy = self.solve(y)
        d = float(w @ Hy)
        if not (np.isfinite(d) and abs(d) > 1e-12 * abs(float(w @ s))):
            return self
        return Broyden(self.factors, self.updates + ((s - Hy, w, d),))


@dataclass(frozen=True)
class Bordered:
    """Solves with the bordered matrix K = [[A, b], [c^T, d]] from factors of
    A (block elimination: no factorisation of K),

        A x_b = b,   y = (g - c . A^(-1) f) / (d - c . x_b),   x = A^(-1) f - y x_b

    for K [x; y] = [f; g].  Exact where A's factors are; a preconditioner
    for K where they are those of a nearby matrix.  Raises
    :class:`SingularMatrix` when the Schur complement d - c . x_b vanishes."""
    factors: object          # anything with .solve (Factors, Broyden)
    x_b: np.ndarray
    c: np.ndarray
    schur: float

    @classmethod
    def of(cls, factors, b, c, d: float) -> "Bordered":
        x_b = factors.solve(np.asarray(b, dtype=float))
        c = np.asarray(c, dtype=float)
        schur = float(d - c @ x_b)
        if not np.isfinite(schur) or schur == 0.0:
            raise SingularMatrix("a zero Schur complement of the bordered matrix")
        return cls(factors, x_b, c, schur)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """[x; y] with K [x; y] = rhs."""
        rhs = np.asarray(rhs)
        x_f = self.factors.solve(rhs[:-1])
        y = (rhs[-1] - self.c @ x_f) / self.schur
        return np.append(x_f - y * self.x_b, y)


def preconditioned_solve(apply, preconditioner, b, scale=None, rtol: float = 1e-6,
                         maxiter: int = 30):
    """x with A x = b, A known only by its product ``apply(v)``, by GMRES
    (scipy's) on the left-preconditioned system in scaled unknowns y = x / s,

        P^(-1) A (s y) / s = P^(-1) b / s,

    where P^(-1) is ``preconditioner.solve`` (the LU factors of a nearby
    matrix).  The preconditioned residual is then the error of y to first
    order, the quantity a Newton update is judged by.  Returns x when that
    residual is at most ``rtol`` times the size of P^(-1) b / s (2-norm)
    within two cycles of ``maxiter`` iterations, else None (the factors
    are too far from A: refactor).

    Parameters
    ----------
    apply : callable(v) -> ndarray      A v
    preconditioner : object with .solve(v) -> P^(-1) v
    b : ndarray
    scale : ndarray or float, optional  the unknowns' sizes s (default 1)
    rtol : float
    maxiter : int                       GMRES iterations of a restart cycle
    """
    b = np.asarray(b, dtype=float)
    n = len(b)
    s = np.broadcast_to(np.asarray(1.0 if scale is None else scale, dtype=float), (n,))
    rhs = preconditioner.solve(b) / s
    size = float(np.linalg.norm(rhs))
    if size == 0.0:
        return np.zeros(n)
    if not np.isfinite(size):
        return None
    op = spla.LinearOperator((n, n), dtype=float,
                             matvec=lambda y: preconditioner.solve(apply(s * y)) / s)
    # GMRES's own estimate of the residual runs ahead of the true one where
    # the product carries rounding: aim a decade lower, allow a second
    # cycle, and judge the true residual
    y, _ = spla.gmres(op, rhs, x0=rhs, rtol=rtol / 10, atol=0.0, restart=maxiter, maxiter=2)
    if not np.all(np.isfinite(y)):
        return None
    if float(np.linalg.norm(op.matvec(y) - rhs)) > rtol * size:
        return None
    return s * y
