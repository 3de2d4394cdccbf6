"""Chebyshev collocation core built on :mod:`numpy.polynomial.chebyshev`.

Everything here works on the reference interval ``s in [-1, 1]``; a physical
interval ``[a, b]`` is reached with the affine map ``x = a + (b - a)(s + 1)/2``
(:func:`to_interval`), under which ``d/dx = 2/(b - a) d/ds``.

Values live on Chebyshev points of the second kind (``numpy.polynomial.
chebyshev.chebpts2``, ascending, end points included).  Coefficients are the
Chebyshev-series coefficients of the interpolant.  Differentiation matrices are
``V C^k V^{-1}`` with ``V`` the Chebyshev-Vandermonde matrix and ``C`` the
coefficient-space derivative (``chebder``), so that a k-th derivative is exact
for polynomials of degree < n and never formed by repeated products.

The rectangular-collocation projection of Driscoll & Hale (2016) is
:func:`resample`: values on the n-point grid to the (n - k)-point grid of the
first kind.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as C

__all__ = [
    "nodes", "first_kind", "vandermonde", "coefficients", "diff", "interp",
    "resample", "quad_weights", "tail", "to_interval",
]


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@lru_cache(maxsize=None)
def nodes(n: int) -> np.ndarray:
    """Chebyshev points of the second kind on [-1, 1], ascending (n >= 2)."""
    if n < 2:
        raise ValueError(f"n = {n}: a Chebyshev grid needs at least 2 points")
    return _readonly(C.chebpts2(n))


@lru_cache(maxsize=None)
def first_kind(n: int) -> np.ndarray:
    """Chebyshev points of the first kind on (-1, 1), ascending (n >= 1)."""
    return _readonly(C.chebpts1(n))


@lru_cache(maxsize=None)
def vandermonde(n: int) -> np.ndarray:
    """``V[j, k] = T_k(s_j)`` on the n second-kind points."""
    return _readonly(C.chebvander(nodes(n), n - 1))


@lru_cache(maxsize=None)
def _values_to_coeffs(n: int) -> np.ndarray:
    return _readonly(np.linalg.inv(vandermonde(n)))


def coefficients(values: np.ndarray) -> np.ndarray:
    """Chebyshev coefficients of the interpolant through ``values`` (axis 0)."""
    values = np.asarray(values)
    return _values_to_coeffs(values.shape[0]) @ values


@lru_cache(maxsize=None)
def diff(n: int, k: int = 1) -> np.ndarray:
    """k-th derivative matrix d^k/ds^k on the n-point second-kind grid."""
    if k == 0:
        return _readonly(np.eye(n))
    dc = C.chebder(np.eye(n), m=k, axis=0)           # (n - k) x n coefficient map
    dc = np.vstack([dc, np.zeros((k, n))])[:n]
    return _readonly(vandermonde(n) @ dc @ _values_to_coeffs(n))


def _bary_weights(n: int) -> np.ndarray:
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def interp(n: int, s_out) -> np.ndarray:
    """Barycentric interpolation matrix from the n-point grid to ``s_out``.

    Uses the second (true) barycentric formula with the weights of the
    Chebyshev points of the second kind (Berrut & Trefethen 2004); a target
    point that coincides with a node copies that node's value.
    """
    s = nodes(n)
    s_out = np.atleast_1d(np.asarray(s_out, dtype=float))
    w = _bary_weights(n)
    diffs = s_out[:, None] - s[None, :]
    exact = diffs == 0.0
    diffs[exact] = 1.0
    m = w[None, :] / diffs
    m /= m.sum(axis=1, keepdims=True)
    rows = np.nonzero(exact.any(axis=1))[0]
    m[rows] = exact[rows].astype(float)
    return m


@lru_cache(maxsize=None)
def resample(n: int, m: int) -> np.ndarray:
    """Projection from the n-point second-kind grid to m first-kind points."""
    return _readonly(interp(n, first_kind(m)))


@lru_cache(maxsize=None)
def antiderivative(n: int) -> np.ndarray:
    """``Q @ values`` = int_{-1}^{s} f ds' at the n second-kind points (exact for
    the degree n - 1 interpolant: ``numpy.polynomial.chebyshev.chebint``)."""
    c = C.chebint(_values_to_coeffs(n), lbnd=-1.0)
    return _readonly(C.chebvander(nodes(n), n) @ c)


@lru_cache(maxsize=None)
def quad_weights(n: int) -> np.ndarray:
    """Clenshaw-Curtis weights on [-1, 1]: ``sum(w * f(s)) = int f ds``."""
    k = np.arange(n)
    moments = np.where(k % 2 == 0, 2.0 / (1.0 - k.astype(float) ** 2 + (k % 2)), 0.0)
    return _readonly(moments @ _values_to_coeffs(n))


def tail(values: np.ndarray, width: int = 4) -> float:
    """Coefficient-decay diagnostic: ``max|c_k|`` over the last ``width``
    coefficients relative to ``max|c_k|``.  Near machine epsilon for a
    resolved function; O(1) for an unresolved one."""
    c = np.abs(coefficients(values))
    if c.ndim > 1:
        c = c.max(axis=tuple(range(1, c.ndim)))
    top = c.max()
    return 0.0 if top == 0.0 else float(c[-width:].max() / top)


def to_interval(s, a, b):
    """Map reference points ``s in [-1, 1]`` to ``[a, b]``."""
    return a + (b - a) * (np.asarray(s) + 1.0) / 2.0
