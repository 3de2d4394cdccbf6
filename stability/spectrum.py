"""The smallest eigenvalue lambda_min(delta, m) with spurious-mode rejection."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import eigen
from .operator import assemble
from .settings import DEFAULTS

__all__ = ["Eigenpair", "smallest", "smallest_of", "lambda_min", "MODE_TAIL_TOL"]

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
    m: float
    N: int
    backend: str


def smallest_of(P, backend: str = DEFAULTS.backend, k: int = 8, target: float = 0.0,
                options=None) -> tuple[Eigenpair, np.ndarray]:
    """lambda_min of the assembled pencil ``P`` and its reduced eigenvector y.

    Eigenvalues are scanned upward in real part; one whose eigenfunction f is
    not resolved on the grid it was solved on (Chebyshev tail > MODE_TAIL_TOL)
    is rejected as spurious, and the count of rejections is reported.
    Returns (Eigenpair, y) with P.lhs y = lambda P.rhs y.
    """
    spec = eigen.solve(P.lhs, P.rhs, backend=backend, k=k, target=target, options=options)
    rejected = 0
    for val, vec in zip(spec.values, spec.vectors.T):
        tail = P.tail(vec)
        if tail < MODE_TAIL_TOL:
            f, phi = P.mode(vec)
            return Eigenpair(float(val.real), float(val.imag), P.x, np.real(f),
                             None if phi is None else np.real(phi), tail, rejected, P.m,
                             P.N, backend), vec
        rejected += 1
    raise RuntimeError(f"no resolved eigenvalue for m = {P.m} at N = {P.N} with backend "
                       f"{backend!r} ({rejected} rejected as unresolved): raise N")


def smallest(base, m: float, model: str = DEFAULTS.model, N: int = DEFAULTS.N,
             backend: str = DEFAULTS.backend, k: int = 8, target: float = 0.0,
             options=None) -> Eigenpair:
    """lambda_min of the m-mode operator about ``base`` with its eigenfunction
    (:func:`smallest_of` of :func:`stability.operator.assemble`)."""
    P = assemble(base, m, model=model, N=N)
    return smallest_of(P, backend, k, target, options)[0]


def lambda_min(base, m, settings) -> float:
    """The smallest resolved eigenvalue of mode m about ``base`` with a Settings'
    model, N and backend."""
    return smallest(base, m, model=settings.model, N=settings.N,
                    backend=settings.backend).value
