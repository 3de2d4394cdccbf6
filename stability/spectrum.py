"""The smallest eigenvalue lambda_min(delta, m) and its resolution checks."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from basestates import chebyshev as cheb
from . import eigen
from .operator import DEFAULT_MODEL, assemble

__all__ = ["Eigenpair", "smallest", "TAIL_TOL", "DRIFT_TOL"]

#: an eigenvector whose Chebyshev tail exceeds this is unresolved (spurious)
TAIL_TOL = 1e-3
#: drift ratio below which an eigenvalue is confirmed by a second resolution
DRIFT_TOL = 1e-5


@dataclass(frozen=True, eq=False)
class Eigenpair:
    """The smallest resolved eigenvalue of one mode and its eigenfunction."""

    value: float
    imag: float
    x: np.ndarray
    f: np.ndarray
    phi: np.ndarray | None
    tail: float
    rejected: int          # smaller eigenvalues rejected as unresolved
    m: int
    N: int
    backend: str


def smallest(base, m: int, model: str = DEFAULT_MODEL, N: int = 48, backend: str = "dense",
             k: int = 8, target: float = 0.0, options=None) -> Eigenpair:
    """lambda_min of the m-mode operator about ``base`` with its eigenfunction.

    Eigenvalues are scanned upward in real part; one whose eigenfunction f is
    not resolved on the grid (Chebyshev tail > TAIL_TOL) is rejected as
    spurious, and the count of rejections is reported.
    """
    P = assemble(base, m, model=model, N=N)
    spec = eigen.solve(P.A, P.B, backend=backend, k=k, target=target, options=options)
    rejected = 0
    for val, vec in zip(spec.values, spec.vectors.T):
        f, phi = P.mode(vec)
        tail = cheb.tail(np.real(f) if P.x.size == f.size else f)
        if tail < TAIL_TOL:
            return Eigenpair(float(val.real), float(val.imag), P.x, np.real(f),
                             None if phi is None else np.real(phi), tail, rejected, m, N,
                             backend)
        rejected += 1
    raise RuntimeError(f"no resolved eigenvalue for m = {m} at N = {N} with backend "
                       f"{backend!r} ({rejected} rejected as unresolved): raise N")
