"""Stability of an m-fold state against every angular perturbation (Bloch-Floquet).

The m-fold state is invariant under the rotation by 2 pi / m, so its
linearisation on the whole disk splits into blocks by the Bloch index j:
perturbations u = exp(i j theta) v(theta) with v of period 2 pi / m hold
the harmonics k m + j (k any integer), and j, -j give complex-conjugate
blocks, so j = 0 .. floor(m / 2) is every block (docs/postbuckling.md
section 7).  Block j is the sector problem's Jacobian with three changes:

* the unknowns live on the whole period (the sector and its mirror image,
  2 n_theta points: :class:`~postbuckling.angular.Period`), both parities;
* the angular derivative of a perturbation is that of the wave,
  d/dtheta -> d/dtheta + i j on v, while the state's own fields keep theirs;
* the indenter rows of each coefficient use its wavenumber |k m + j|.

It is assembled by evaluating the residual of :mod:`postbuckling.fvk` in
forward-mode arithmetic (:mod:`postbuckling.dual`), the state as the value
and the identity on the block's unknowns (W, Phi, Phi_out and R(theta) at
the period's points) as the changes: the same equations, no second
linearisation to keep in step.

Each block is a pencil of the linear toolkit's kind (the mass on the W
equation, docs/derivation.md section 4):

    J_j y = lambda M y,   M = the collocated Eulerian W on the W-equation rows,

so that at an axisymmetric state block j holds the toolkit's operators of
the harmonics |k m + j|, eigenvalue for eigenvalue; its spectrum is
:mod:`postbuckling.spectra`'s.  The rotation of a wrinkled state is a
neutral direction of block 0: y_rot = d q / d theta (:func:`rotation`).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from harness.blas import single_threaded

from .angular import Period
from .dual import Dual, Pair
from .fvk import Discretisation, Fields, punch_rows, row_blocks
from .pencil import mass

__all__ = ["WaveBasis", "WaveDiscretisation", "Block", "block", "wave_jacobian", "on_period",
           "rotation"]

#: the entries (unknowns x batch) of one tangent array in an assembly chunk
_CHUNK = 1_000_000


@dataclass(frozen=True)
class WaveBasis:
    """The angular basis of block j: the state's derivative on the value, the
    wave's on the changes (the :class:`~postbuckling.dual.Pair` of each map)."""

    state: Period
    wave: Period

    @property
    def n(self) -> int:
        return self.state.n

    @cached_property
    def d_even(self) -> Pair:
        return Pair(self.state.d, self.wave.d)

    @property
    def d_odd(self) -> Pair:
        return self.d_even

    @cached_property
    def to_coefficients(self) -> Pair:
        return Pair(self.state.to_coefficients, self.wave.to_coefficients)

    @cached_property
    def wavenumbers(self) -> Pair:
        return Pair(self.state.wavenumbers, self.wave.wavenumbers)

    def filtered(self, gain) -> Pair:
        """The state's and the wave's :meth:`Period.filtered` of ``gain``."""
        return Pair(self.state.filtered(gain), self.wave.filtered(gain))


@dataclass(frozen=True)
class WaveDiscretisation(Discretisation):
    """The discrete problem of Bloch block j on the period (n_theta points
    there); a :class:`~postbuckling.fvk.Discretisation` whose basis is a
    :class:`WaveBasis`."""

    j: int = 0

    @cached_property
    def basis(self) -> WaveBasis:
        return WaveBasis(Period(self.m, self.n_theta, 0), Period(self.m, self.n_theta, self.j))

    @cached_property
    def punch_rows(self) -> Pair:
        return Pair(punch_rows(self.basis.state.wavenumbers),
                    punch_rows(self.basis.wave.wavenumbers))


def on_period(disc: Discretisation, q) -> Fields:
    """The sector state q of ``disc`` on the period's 2 n_theta points
    (its cosine series evaluated there; exact)."""
    period = Period(disc.m, 2 * disc.n_theta)
    return disc.unpack(q).resampled(disc.basis.evaluate(disc.basis.to_coefficients,
                                                        period.points))


def rotation(disc: Discretisation, q) -> np.ndarray:
    """y_rot = d q / d theta on the period's points (the rotation's neutral
    direction; real), in the unknowns of block 0."""
    wd = _wave_discretisation(disc, 0)
    f = on_period(disc, q)
    D = wd.basis.state.d
    return wd.pack(f.resampled(D))


@dataclass(frozen=True, eq=False)
class Block:
    """Bloch block j at one state: J y = lambda M y.

    disc : the block's WaveDiscretisation (period grid)
    J : (S, S), complex unless j = 0 or 2 j = m; M : real sparse (S, S), the
        collocated Eulerian W on the W-equation rows (:func:`postbuckling.pencil.mass`)
    C : sparse (size, S): the block's unknowns y in those of ``disc`` (q = C y);
        for j = 0 without the unpaired harmonic n m / 2 (:func:`_paired`), else I
    residual : the state's residual on the period grid (a check: it is the
        sector's at the sector's points, and its mirror image)
    """

    disc: WaveDiscretisation
    J: np.ndarray
    M: np.ndarray
    C: np.ndarray
    residual: np.ndarray


def _paired(wd: WaveDiscretisation) -> tuple:
    """(rows, cols): the j = 0 block without the unpaired harmonic k = -n/2.

    On n points per period the harmonic n m / 2 has one real function
    (sin(n m theta / 2) at the points), whose derivative vanishes there: a
    mode of the grid, not of the disk.  ``cols`` (n, n - 1) spans the
    functions orthogonal to it; it acts on every group of n unknowns (one
    field at one s node, or R).  ``rows`` (groups, n, n - 1) acts on every
    group of n rows: ``cols`` on the value rows, and on the coefficient rows
    the map that drops k = -n/2 and makes the others real (the pair k, -k of
    a real function is one complex number).  The block is rows^T J cols,
    group by group (:func:`_reduce`)."""
    t = wd.n_theta
    alt = (-1.0) ** np.arange(t)[None, :]
    Q = sla.null_space(alt)                                    # (t, t - 1), real
    T = np.zeros((t, t - 1), dtype=complex)    # coefficient rows: k, -k -> real, imaginary
    T[0, 0] = 1.0
    for k in range(1, t // 2):
        T[k, 2 * k - 1] = T[t - k, 2 * k - 1] = 0.5
        T[k, 2 * k], T[t - k, 2 * k] = -0.5j, 0.5j
    parts = []
    for count, space in wd.row_spaces:
        parts += [Q if space == "value" else T] * count
    return np.array(parts), Q


def _reduce(A, rows, cols) -> np.ndarray:
    """rows^T A cols with both acting group by group (:func:`_paired`)."""
    g, t, r = rows.shape
    A = (A.reshape(A.shape[0], -1, t) @ cols).reshape(A.shape[0], -1)      # columns
    return np.einsum("gtk,gtc->gkc", rows, A.reshape(g, t, -1)).reshape(g * r, -1)


def _wave_discretisation(disc: Discretisation, j: int) -> WaveDiscretisation:
    if not 0 <= j <= disc.m // 2:
        raise ValueError(f"j = {j}: the Bloch index runs over 0 .. floor(m / 2) = {disc.m // 2}")
    return WaveDiscretisation(disc.problem, disc.m, disc.n_in, disc.n_out, 2 * disc.n_theta,
                              j=j)


def wave_jacobian(disc: Discretisation, q, delta: float, j: int) -> tuple:
    """(wd, J, residual): the Jacobian of the whole period in Bloch waves j
    about the sector state q (every unknown of ``wd``, unreduced), and the
    state's residual on the period grid."""
    wd = _wave_discretisation(disc, j)
    return (wd,) + _jacobian(wd, on_period(disc, q), delta)


def _jacobian(wd: WaveDiscretisation, f: Fields, delta: float) -> tuple:
    """(J, residual) of :func:`wave_jacobian` for the state f on the period."""
    S = wd.size
    t = wd.n_theta
    a, b, c = np.cumsum(wd.sizes[:3])
    J, base = np.empty((S, S), dtype=complex, order="F"), None      # filled chunk by chunk
    width = max(1, _CHUNK // max(1, wd.n_in * t))
    for c0 in range(0, S, width):
        c1 = min(S, c0 + width)
        E = np.zeros((S, c1 - c0), dtype=complex)
        E[np.arange(c0, c1), np.arange(c1 - c0)] = 1.0
        duals = Fields(Dual(f.W, E[:a].reshape(wd.n_in, t, -1)),
                       Dual(f.phi_in, E[a:b].reshape(wd.n_in, t, -1)),
                       Dual(f.phi_out, E[b:c].reshape(wd.n_out, t, -1)),
                       Dual(f.R, E[c:]))
        out = row_blocks(wd, duals, delta)
        J[:, c0:c1] = np.concatenate([x.t.reshape(-1, c1 - c0) for x in out])
        if base is None:
            base = np.concatenate([np.ravel(x.b) for x in out])
    return J, base


@single_threaded
def block(disc: Discretisation, q, delta: float, j: int) -> Block:
    """Bloch block j of the sector state q at lift delta (module docstring)."""
    wd = _wave_discretisation(disc, j)
    f = on_period(disc, q)
    J, base = _jacobian(wd, f, delta)
    M = mass(wd, wd.basis.state, f)
    C = sp.identity(wd.size, format="csr")
    if j == 0:
        rows, cols = _paired(wd)
        J, M = _reduce(J, rows, cols), sp.csr_matrix(_reduce(M.toarray(), rows, cols).real)
        C = sp.block_diag([cols] * (wd.size // wd.n_theta), format="csr")
    if j == 0 or 2 * j == disc.m:
        J = J.real.copy() if np.abs(J.imag).max() <= 1e-12 * np.abs(J).max() else J
    return Block(wd, J, M, C, base)
