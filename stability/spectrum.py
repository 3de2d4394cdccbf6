"""The smallest eigenvalue lambda_min(delta, m) with spurious-mode rejection."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import eigen
from .operator import assemble
from .settings import DEFAULTS

__all__ = ["Eigenpair", "smallest", "MODE_TAIL_TOL"]

#: an eigenfunction whose Chebyshev tail exceeds this is unresolved (spurious)
MODE_TAIL_TOL = 1e-3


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


def smallest(base, m: int, model: str = DEFAULTS.model, N: int = DEFAULTS.N,
             backend: str = DEFAULTS.backend, k: int = 8, target: float = 0.0,
             options=None) -> Eigenpair:
    """lambda_min of the m-mode operator about ``base`` with its eigenfunction.

    Eigenvalues are scanned upward in real part; one whose eigenfunction f is
    not resolved on the grid it was solved on (Chebyshev tail > MODE_TAIL_TOL)
    is rejected as spurious, and the count of rejections is reported.
    """
    P = assemble(base, m, model=model, N=N)
    spec = eigen.solve(P.lhs, P.rhs, backend=backend, k=k, target=target, options=options)
    rejected = 0
    for val, vec in zip(spec.values, spec.vectors.T):
        tail = P.tail(vec)
        if tail < MODE_TAIL_TOL:
            f, phi = P.mode(vec)
            return Eigenpair(float(val.real), float(val.imag), P.x, np.real(f),
                             None if phi is None else np.real(phi), tail, rejected, m, N,
                             backend)
        rejected += 1
    raise RuntimeError(f"no resolved eigenvalue for m = {m} at N = {N} with backend "
                       f"{backend!r} ({rejected} rejected as unresolved): raise N")
