"""Generalised eigensolvers behind one interface.

``solve(lhs, rhs, backend, k, target)`` returns the eigenvalues of
lhs y = lambda rhs y nearest ``target`` (all of them for the dense backend),
sorted by real part, with their eigenvectors.

Backends
--------
dense  : scipy.linalg.eig (LAPACK ggev, the QZ algorithm); the default.
sparse : ARPACK (scipy.sparse.linalg.eigs) in shift-invert mode on the
         operator (lhs - sigma rhs)^-1 rhs, factorised once by SuperLU.
slepc  : SLEPc EPS, problem type GNHEP, spectral transformation sinvert
         with target sigma, which = TARGET_REAL, KSP preonly + PC LU, on
         dense PETSc matrices (LAPACK LU with pivoting); scipy.sparse input
         becomes AIJ with a nonzero-diagonal reordering.
         Options can be passed through the PETSc options database, e.g.
         ``-eps_nev 8 -st_pc_factor_mat_solver_type petsc``.

With a singular rhs (the unreduced pencil of :attr:`Pencil.full`), infinite
eigenvalues are mapped to 0 by the shift-invert transformation
theta = 1 / (lambda - sigma) and never reach the wanted end of the spectrum.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .settings import BACKENDS

__all__ = ["BACKENDS", "Spectrum", "solve", "SlepcMissing", "slepc_available",
           "require_backend", "drift", "SLEPC_HINT"]

SLEPC_HINT = ("install PETSc and SLEPc for Python: `pip install petsc petsc4py slepc "
              "slepc4py` (a source build of about 20 minutes on 2 cores; needs a C "
              "compiler and Debian's libopenblas-dev liblapack-dev), or `pip install "
              "'sheet-stability[slepc]'`; or use backend='dense'")


class SlepcMissing(ImportError):
    """backend='slepc' was asked for but slepc4py / petsc4py cannot be imported."""


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Eigenvalues (sorted by real part) and the matching eigenvectors (columns)."""

    values: np.ndarray
    vectors: np.ndarray
    backend: str


def slepc_available() -> bool:
    try:
        _import_slepc()
        return True
    except SlepcMissing:
        return False


def require_backend(backend: str) -> None:
    """Raise :class:`SlepcMissing` (with the install hint) if ``backend`` is
    'slepc' and SLEPc cannot be imported here."""
    if backend == "slepc":
        _import_slepc()


def _import_slepc():
    try:
        import petsc4py  # noqa: F401
        from petsc4py import PETSc
        import slepc4py  # noqa: F401
        from slepc4py import SLEPc
    except ImportError as exc:
        raise SlepcMissing(f"backend 'slepc' needs slepc4py and petsc4py ({exc}); "
                           + SLEPC_HINT) from exc
    return PETSc, SLEPc


def _sorted(vals, vecs, backend):
    order = np.lexsort((vals.imag, vals.real))
    return Spectrum(vals[order], vecs[:, order], backend)


def _dense(lhs, rhs):
    vals, vecs = sla.eig(lhs, rhs, check_finite=True)
    finite = np.isfinite(vals)
    return _sorted(vals[finite], vecs[:, finite], "dense")


def _sparse(lhs, rhs, k, target):
    n = lhs.shape[0]
    k = min(k, n - 2)
    lu = spla.splu(sp.csc_matrix(lhs - target * rhs))
    rhs_s = sp.csr_matrix(rhs)
    op = spla.LinearOperator((n, n), matvec=lambda v: lu.solve(rhs_s @ v), dtype=float)
    theta, vecs = spla.eigs(op, k=k, which="LM", tol=1e-13, maxiter=20 * n)
    keep = np.abs(theta) > 1e-300
    return _sorted(target + 1.0 / theta[keep], vecs[:, keep], "sparse")


def _slepc(lhs, rhs, k, target, options=None):
    PETSc, SLEPc = _import_slepc()
    comm = PETSc.COMM_SELF
    opts = PETSc.Options()
    options = dict(options or {})
    if sp.issparse(lhs):    # PETSc's own LU does not pivot: put nonzeros on the diagonal
        options.setdefault("st_pc_factor_nonzeros_along_diagonal", 1e-14)
    for key, val in options.items():
        opts[key] = val

    def mat(a):
        # Collocation matrices are dense: MATSEQDENSE factorises with LAPACK's
        # partially pivoted LU.  (PETSc's own sparse LU does not pivot and stops
        # on the zero diagonal of the boundary rows of the unreduced pencil;
        # sparse input therefore gets the nonzero-diagonal reordering.)
        if sp.issparse(a):
            C, n = sp.coo_matrix(a), a.shape[0]   # PETSc LU needs the diagonal stored
            diag = np.arange(n)
            a = sp.coo_matrix((np.r_[C.data, np.zeros(n)], (np.r_[C.row, diag],
                               np.r_[C.col, diag])), shape=a.shape).tocsr()
            return PETSc.Mat().createAIJ(size=a.shape, csr=(a.indptr, a.indices, a.data),
                                         comm=comm)
        return PETSc.Mat().createDense(size=a.shape, array=np.array(a, dtype=float), comm=comm)

    m_lhs, m_rhs = mat(lhs), mat(rhs)
    eps = SLEPc.EPS().create(comm=comm)
    try:
        eps.setOperators(m_lhs, m_rhs)
        eps.setProblemType(SLEPc.EPS.ProblemType.GNHEP)
        eps.setDimensions(nev=min(k, lhs.shape[0] - 1))
        eps.setTarget(target)
        eps.setWhichEigenpairs(SLEPc.EPS.Which.TARGET_REAL)
        eps.setTolerances(tol=1e-13, max_it=1000)
        st = eps.getST()
        st.setType(SLEPc.ST.Type.SINVERT)
        ksp = st.getKSP()
        ksp.setType(PETSc.KSP.Type.PREONLY)
        ksp.getPC().setType(PETSc.PC.Type.LU)
        eps.setFromOptions()
        eps.solve()
        nconv = eps.getConverged()
        vals = np.empty(nconv, dtype=complex)
        vecs = np.empty((lhs.shape[0], nconv), dtype=complex)
        vr, vi = m_lhs.createVecs()
        for i in range(nconv):
            vals[i] = eps.getEigenpair(i, vr, vi)
            vecs[:, i] = vr.getArray() + 1j * vi.getArray()
    finally:
        eps.destroy()
        m_lhs.destroy()
        m_rhs.destroy()
        for key in options:      # leave the global options database as found
            opts.delValue(key)
    return _sorted(vals, vecs, "slepc")


def solve(lhs, rhs, backend: str = "dense", k: int = 6, target: float = 0.0,
          options: dict | None = None) -> Spectrum:
    """Eigenpairs of lhs y = lambda rhs y (see module docstring)."""
    if backend == "dense":
        return _dense(lhs, rhs)
    if backend == "sparse":
        return _sparse(lhs, rhs, k, target)
    if backend == "slepc":
        return _slepc(lhs, rhs, k, target, options)
    raise ValueError(f"backend = {backend!r}: choose one of {BACKENDS}")


def drift(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Nearest-neighbour drift ratio delta_j of eigentools (Boyd's criterion).

    For each eigenvalue of the low-resolution set, the distance to the nearest
    eigenvalue of the high-resolution set divided by its separation from its
    own neighbours in the low set.  Small delta (say < 1e-6) marks a converged,
    physical eigenvalue; spurious ones drift with N and have delta ~ 1.
    """
    low = np.asarray(low)
    high = np.asarray(high)
    if low.size == 0 or high.size == 0:
        return np.ones(low.size)
    dist = np.abs(low[:, None] - high[None, :]).min(axis=1)
    lo = np.sort_complex(low)
    order = np.argsort(np.argsort(low.real + 1j * low.imag))
    gaps = np.abs(np.diff(lo))
    sep = np.empty(lo.size)
    if lo.size == 1:
        sep[:] = max(abs(lo[0]), 1.0)
    else:
        sep[0] = gaps[0]
        sep[-1] = gaps[-1]
        sep[1:-1] = 0.5 * (gaps[:-1] + gaps[1:])
    sep = np.maximum(sep, 1e-300)
    return dist / sep[order]
