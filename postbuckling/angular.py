"""Angular collocation: the theta direction of the 2-D solver.

A state with m-fold mirror symmetry (stage 1) lives on the sector
0 < theta < pi / m; W and the Airy function Phi are even about both ends
(cosine series in phi = m theta), their theta-derivatives odd (sine series).
:class:`Sector` collocates at the n interior points phi_j = (j + 1/2) pi / n
(the DCT-II points), where

    even functions:  sum_{k=0}^{n-1} c_k cos(k m theta)
    odd functions:   sum_{k=1}^{n}   s_k sin(k m theta)

are interpolated exactly.  A basis offers the values-to-coefficients map of
even functions, the wavenumber of each coefficient (for the per-harmonic
conditions at the indenter) and two differentiation matrices, one for even
and one for odd input.  The whole disk (stage 2) is another basis with the
same interface (a periodic Fourier grid, both matrices equal), not a new
solver.  docs/postbuckling.md section 2.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["Sector"]


@dataclass(frozen=True)
class Sector:
    """The sector 0 < theta < pi / m with mirror symmetry at both ends.

    Parameters
    ----------
    m : int    the symmetry: harmonics 0, m, 2m, ... (m >= 2)
    n : int    collocation points (and even harmonics k = 0 .. n - 1)
    """

    m: int
    n: int

    def __post_init__(self):
        if int(self.m) != self.m or self.m < 2:
            raise ValueError(f"m = {self.m}: the number of folds must be an integer >= 2")
        if int(self.n) != self.n or self.n < 1:
            raise ValueError(f"n_theta = {self.n}: needs at least 1 angular point")

    @cached_property
    def phi(self) -> np.ndarray:
        """m theta at the collocation points, in (0, pi)."""
        return (np.arange(self.n) + 0.5) * np.pi / self.n

    @cached_property
    def points(self) -> np.ndarray:
        """theta at the collocation points."""
        return self.phi / self.m

    @cached_property
    def wavenumbers(self) -> np.ndarray:
        """The angular wavenumber k m of each even coefficient."""
        return self.m * np.arange(self.n)

    @cached_property
    def _cos(self) -> np.ndarray:
        return np.cos(np.outer(self.phi, np.arange(self.n)))

    @cached_property
    def to_coefficients(self) -> np.ndarray:
        """Values of an even function -> its cosine coefficients c_k."""
        return np.linalg.inv(self._cos)

    def evaluate(self, coefficients, theta) -> np.ndarray:
        """An even function from its cosine coefficients at any theta."""
        k = np.arange(self.n)
        return np.cos(np.outer(np.atleast_1d(theta), k * self.m)) @ coefficients

    @cached_property
    def d_even(self) -> np.ndarray:
        """d/dtheta of an even function (values -> values of an odd one)."""
        k = np.arange(self.n)
        return (-k * self.m * np.sin(np.outer(self.phi, k))) @ self.to_coefficients

    @cached_property
    def d_odd(self) -> np.ndarray:
        """d/dtheta of an odd function (values -> values of an even one)."""
        k = np.arange(1, self.n + 1)
        sin = np.sin(np.outer(self.phi, k))
        return (k * self.m * np.cos(np.outer(self.phi, k))) @ np.linalg.inv(sin)

    def mean(self, values) -> np.ndarray:
        """The angular mean of an even function (its coefficient c_0), axis -1."""
        return np.asarray(values) @ self.to_coefficients[0]

    def harmonic(self, values, k: int = 1) -> np.ndarray:
        """The coefficient of cos(k m theta) of an even function, axis -1."""
        return np.asarray(values) @ self.to_coefficients[k]
