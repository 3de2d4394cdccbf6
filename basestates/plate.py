"""The small-lift plate: the linear solution that starts every continuation.

For d/h -> 0 the lifted disk is a linear plate under its weight (docs/
derivation.md section 2, the paper's Eqs. 15-17), with the punch offset x0:

    R / l_g = x0 + 2^(3/2) delta^(1/4)                        (Eq. 16)
    W = delta (1 - xi^4 + 4 xi^2 ln xi),  xi = (x - x0) / (R - x0)   (Eq. 15)
    F / (rho g h l_g^2) = 4 pi delta^(1/2) + pi x0^2          (Eq. 17, plus the punch's weight)

It is exact as delta -> 0 (tests/test_lifted.py) and a guess that Newton's
method converges from at delta = 0.05 in both the 1-D and the 2-D solver.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["radius", "deflection", "force"]


def radius(x0: float, delta: float) -> float:
    """R / l_g of the small-lift plate (Eq. 16)."""
    return x0 + 2.0 ** 1.5 * delta ** 0.25


def deflection(delta: float, x, x0: float, X: float) -> np.ndarray:
    """W = w / h at the points x of x0 <= x <= X (Eq. 15)."""
    xi = (np.asarray(x, dtype=float) - x0) / (X - x0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return delta * (1.0 - xi ** 4 + 4.0 * xi ** 2 * np.where(xi > 0, np.log(xi), 0.0))


def force(x0: float, delta: float) -> float:
    """F / (rho g h l_g^2) of the small-lift plate (Eq. 17)."""
    return 4.0 * math.pi * math.sqrt(delta) + math.pi * x0 ** 2
