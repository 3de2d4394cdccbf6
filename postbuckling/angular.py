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

:class:`Period` is the whole period 0 < theta < 2 pi / m of an m-fold state
(both parities), for the Bloch waves u = exp(i j theta) v(theta) with v of
period 2 pi / m that perturb it (docs/postbuckling.md section 7).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["Sector", "Period"]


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

    def filtered(self, gain) -> np.ndarray:
        """The map from the values of an even function to those of the even
        function whose coefficient of cos(k m theta) is gain(k m) times its
        own (``gain``: a function of the wavenumber array)."""
        return self.evaluate(gain(self.wavenumbers.astype(float))[:, None]
                             * self.to_coefficients, self.points)

    def mean(self, values) -> np.ndarray:
        """The angular mean of an even function (its coefficient c_0), axis -1."""
        return np.asarray(values) @ self.to_coefficients[0]

    def harmonic(self, values, k: int = 1) -> np.ndarray:
        """The coefficient of cos(k m theta) of an even function, axis -1."""
        return np.asarray(values) @ self.to_coefficients[k]


@dataclass(frozen=True)
class Period:
    """The period 0 < theta < 2 pi / m, for Bloch waves of index j.

    A Bloch wave u(theta) = exp(i j theta) v(theta), v of period 2 pi / m, is
    stored by the values of v at the n points phi_l = m theta_l =
    (l + 1/2) 2 pi / n (the sector's points and their mirror images for
    n = 2 n_theta), and interpolated by

        v = sum_k c_k exp(i k phi),   k = -n/2 .. n/2 - 1,

    so u holds the harmonics k m + j.  The derivative of u is the wave of
    the same j whose v' = sum_k i (k m + j) c_k exp(i k phi).  For j = 0
    (the state itself, real) the unpaired harmonic k = -n/2 is not
    differentiated, so the matrix is real.

    Parameters
    ----------
    m : int    the state's symmetry (m >= 2)
    n : int    points per period (even, >= 2)
    j : int    the Bloch index, 0 <= j < m
    """

    m: int
    n: int
    j: int = 0

    def __post_init__(self):
        if int(self.m) != self.m or self.m < 2:
            raise ValueError(f"m = {self.m}: the number of folds must be an integer >= 2")
        if int(self.n) != self.n or self.n < 2 or self.n % 2:
            raise ValueError(f"n = {self.n}: an even number of points per period, >= 2")
        if int(self.j) != self.j or not 0 <= self.j < self.m:
            raise ValueError(f"j = {self.j}: the Bloch index is an integer in [0, m)")

    @cached_property
    def phi(self) -> np.ndarray:
        """m theta at the points, in (0, 2 pi)."""
        return (np.arange(self.n) + 0.5) * 2 * np.pi / self.n

    @cached_property
    def points(self) -> np.ndarray:
        return self.phi / self.m

    @cached_property
    def k(self) -> np.ndarray:
        """The index k of each coefficient (FFT order)."""
        return np.rint(np.fft.fftfreq(self.n, 1.0 / self.n)).astype(int)

    @cached_property
    def harmonics(self) -> np.ndarray:
        """The signed harmonic k m + j of each coefficient."""
        return self.k * self.m + self.j

    @cached_property
    def wavenumbers(self) -> np.ndarray:
        """|k m + j|: the wavenumber each coefficient's indenter rows need."""
        return np.abs(self.harmonics)

    @cached_property
    def _exp(self) -> np.ndarray:
        return np.exp(1j * np.outer(self.phi, self.k))

    @cached_property
    def to_coefficients(self) -> np.ndarray:
        """Values of v -> its coefficients c_k."""
        return self._exp.conj().T / self.n

    @cached_property
    def d(self) -> np.ndarray:
        """d/dtheta of the wave, on the values of v."""
        ik = 1j * self.harmonics.astype(float)
        if self.j == 0:
            ik[self.k == -self.n // 2] = 0.0
        D = (self._exp * ik[None, :]) @ self.to_coefficients
        return D.real.copy() if self.j == 0 else D

    def filtered(self, gain) -> np.ndarray:
        """The map from the values of v to those of the wave whose coefficient
        of harmonic k m + j is gain(|k m + j|) times its own (``gain``: a
        function of the wavenumber array; real for j = 0)."""
        F = (self._exp * gain(self.wavenumbers.astype(float))[None, :]) @ self.to_coefficients
        return F.real.copy() if self.j == 0 else F

    @property
    def d_even(self) -> np.ndarray:
        return self.d

    @property
    def d_odd(self) -> np.ndarray:
        return self.d
