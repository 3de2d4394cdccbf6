"""The Bloch spectra of a state and the verdict: stable against every angular perturbation?

For each Bloch block j = 0 .. floor(m / 2) of :mod:`postbuckling.bloch`
the k eigenvalues of J_j y = lambda M y nearest the shift SHIFT are found by
shift-invert (scipy's ARPACK on the equilibrated LU of J_j - SHIFT M, the
embedded default; or SLEPc's Krylov-Schur with the same transformation).
The shift sits just below zero because block 0 of a wrinkled state is
singular up to aliasing (the rotation): an LU at exactly zero loses the
spectrum around it (measured: spurious complex pairs with negative real
part at sigma = 0, none at -0.01, -0.05, -0.2, whose eigenvalues agree to
1e-7).  Row and column equilibration leave the eigenvalues alone and keep
the LU accurate (the FvK rows and the Airy unknowns differ by ten orders of
magnitude: without it the eigenvalues moved by 1e-4 with the shift).

Verdict (docs/postbuckling.md section 7): the state is stable against block
j when every eigenvalue found has a positive real part, the rotation mode
left out.  The rotation mode is the eigenvector of block 0 whose W is
parallel to that of y_rot = d q / d theta (|cos| > ROTATION_OVERLAP); its
eigenvalue, zero in the continuous problem, measures the angular aliasing of
the collocation and is reported (``rotation``).  Eigenvalues move
continuously along a branch, so one that crosses zero is among those nearest
the shift when it does; a sign change of ``lowest`` between two states is a
secondary bifurcation into the harmonics of that block.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from basestates import chebyshev
from harness.blas import single_threaded

from .bloch import Block, block, on_period, rotation
from .fvk import Discretisation
from .pencil import SHIFT, carried, nearest

__all__ = ["SHIFT", "ROTATION_OVERLAP", "BACKENDS", "Spectrum", "spectrum", "BlockVerdict",
           "verdicts", "mode_tails", "stable", "harmonic_eigenvalue", "Mode", "critical_mode"]

#: |cos| between W of an eigenvector and of d q / d theta that marks the rotation
ROTATION_OVERLAP = 0.9
BACKENDS = ("scipy", "slepc")


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Eigenvalues of one block nearest SHIFT, sorted by real part, and their
    eigenvectors (columns, in the unknowns of the block's discretisation)."""

    j: int
    values: np.ndarray
    vectors: np.ndarray


def _scipy(J, M, k):
    return nearest(J, M, k, SHIFT)


def _slepc(J, M, k):
    from stability.eigen import solve
    r = 1.0 / np.abs(J).max(axis=1)                 # the same equilibration as Factors
    c = 1.0 / np.abs(J * r[:, None]).max(axis=0)
    Js = J * r[:, None] * c[None, :]
    Ms = (sp.diags(r) @ sp.csr_matrix(M) @ sp.diags(c)).toarray()
    n = J.shape[0]
    if np.iscomplexobj(Js):        # PETSc here is real: the realified pencil, each value twice
        Jr = np.block([[Js.real, -Js.imag], [Js.imag, Js.real]])
        Mr = np.block([[Ms.real, -Ms.imag], [Ms.imag, Ms.real]])
        s = solve(Jr, Mr, "slepc", k=2 * k + 2, target=SHIFT)
        vecs = s.vectors[:n] + 1j * s.vectors[n:]
        keep = []              # one of each pair (lambda, conj lambda; a real one twice)
        for i, lam in enumerate(s.values):
            if all(abs(lam - np.conj(s.values[o])) > 1e-6 * max(1.0, abs(lam)) for o in keep):
                keep.append(i)
        vals, vecs = s.values[keep][:k], vecs[:, keep][:, :k]
    else:
        s = solve(Js, Ms, "slepc", k=k, target=SHIFT)
        vals, vecs = s.values, s.vectors
    return vals, c[:, None] * vecs


@single_threaded
def spectrum(b: Block, k: int = 6, backend: str = "scipy") -> Spectrum:
    """The k eigenvalues of the block nearest SHIFT (module docstring)."""
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r}: one of {BACKENDS}")
    vals, vecs = (_scipy if backend == "scipy" else _slepc)(b.J, b.M, k)
    order = np.argsort(vals.real)
    return Spectrum(b.disc.j, vals[order], b.C @ vecs[:, order])


@dataclass(frozen=True)
class BlockVerdict:
    """Block j of one state.

    j : the Bloch index;  values : the eigenvalues found (real parts, sorted),
        the rotation mode left out
    lowest : the smallest of them (lambda_min of the block)
    harmonic : the dominant wavenumber |k m + j| of the lowest mode's W
    imaginary : the imaginary part of the lowest eigenvalue (zero for a
        resolved, self-adjoint-like mode: a large one marks a spurious value)
    rotation : the rotation mode's eigenvalue (block 0 of a wrinkled state;
        None otherwise): the aliasing of the angular collocation
    mode_tails : (radial, angular) coefficient tails of the lowest mode
        (:func:`mode_tails`): how well the grid resolves the mode whose
        eigenvalue is ``lowest``; None where not computed (older files)
    """

    j: int
    values: tuple
    lowest: float
    harmonic: int
    imaginary: float
    rotation: float | None
    mode_tails: tuple | None = None

    @property
    def stable(self) -> bool:
        return self.lowest > 0.0

    def to_dict(self) -> dict:
        return {"j": self.j, "lowest": self.lowest, "harmonic": self.harmonic,
                "imaginary": self.imaginary, "rotation": self.rotation,
                "values": list(self.values),
                "mode_tails": None if self.mode_tails is None else list(self.mode_tails)}


def _w_part(disc, v):
    return disc.unpack(v).W


def _overlap(a, b) -> float:
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na == 0.0 or nb == 0.0:
        return 0.0
    return float(abs(np.vdot(a.ravel(), b.ravel())) / (na * nb))


def _rotation_index(disc: Discretisation, q, b: Block, s: Spectrum):
    """The index in ``s`` of block 0's rotation mode (its W parallel to that
    of dq/dtheta, |cos| > ROTATION_OVERLAP), or None (another block, or an
    axisymmetric state: dq/dtheta = 0)."""
    if b.disc.j != 0:
        return None
    W_rot = _w_part(b.disc, rotation(disc, q))
    over = [_overlap(_w_part(b.disc, v), W_rot) for v in s.vectors.T]
    return int(np.argmax(over)) if over and max(over) > ROTATION_OVERLAP else None


def verdicts(disc: Discretisation, q, delta: float, k: int = 6, backend: str = "scipy",
             blocks=None) -> tuple:
    """The BlockVerdict of the blocks ``blocks`` (default: every j = 0 ..
    floor(m / 2)) of the sector state q at lift delta."""
    out = []
    for j in (range(disc.m // 2 + 1) if blocks is None else blocks):
        b = block(disc, q, delta, j)
        s = spectrum(b, k, backend)
        keep = np.ones(s.values.size, dtype=bool)
        r = _rotation_index(disc, q, b, s)
        rot = None if r is None else float(s.values[r].real)
        if r is not None:
            keep[r] = False
        vals, vecs = s.values[keep], s.vectors[:, keep]
        i = int(np.argmin(vals.real))
        out.append(BlockVerdict(j, tuple(float(v) for v in vals.real), float(vals[i].real),
                                _dominant(b, vecs[:, i]), float(vals[i].imag), rot,
                                mode_tails(b, vecs[:, i])))
    return tuple(out)


def mode_tails(b: Block, vector) -> tuple:
    """(radial, angular): the coefficient tails of a mode of block b, as the
    state's (postbuckling.indicators.spectra) but for a Bloch wave.  For each
    field F of the mode (W, Phi on the lifted patch, Phi on the flat one) the
    coefficients C[n, k] = Chebyshev n in s of the wave's Fourier coefficient
    k (harmonic k m + j), |C| relative to that field's largest:

        radial  = max over fields of max |C[n, :]| over the last two n,
        angular = max over fields of max |C[:, k]| over the two outermost
                  k (k = -n_p / 2 and n_p / 2 - 1 of the n_p period points).

    A mode the grid resolves has both small; they are read, not judged
    (docs/postbuckling.md section 9: on the friction branch's far state the
    eigenvalue moves by 4e-5 from 21 to 29 angular points)."""
    wave = b.disc.basis.wave
    y = b.disc.unpack(vector)
    outer = np.isin(wave.k, (wave.k.min(), wave.k.max()))
    radial = angular = 0.0
    for F in (y.W, y.phi_in, y.phi_out):
        C = np.abs(chebyshev.coefficients(F) @ wave.to_coefficients.T)
        top = C.max()
        if top > 0:
            radial = max(radial, float(C[-2:].max() / top))
            angular = max(angular, float(C[:, outer].max() / top))
    return radial, angular


def stable(blocks) -> bool:
    """Stable against every block (each BlockVerdict's lowest > 0)."""
    return all(b.stable for b in blocks)


def _dominant(b: Block, vector) -> int:
    wave = b.disc.basis.wave
    c = np.abs(_w_part(b.disc, vector) @ wave.to_coefficients.T).max(axis=0)
    return int(wave.wavenumbers[int(np.argmax(c))])


def harmonic_eigenvalue(disc: Discretisation, q, delta: float, j: int, wavenumber: int,
                        k: int = 6) -> float:
    """The lowest eigenvalue (real part) of block j whose mode's W is
    dominated by the harmonic ``wavenumber`` (at an axisymmetric state each
    mode is one harmonic: the toolkit's lambda_min of that m)."""
    b = block(disc, q, delta, j)
    s = spectrum(b, k)
    found = [v.real for v, y in zip(s.values, s.vectors.T) if _dominant(b, y) == wavenumber]
    if not found:
        raise ValueError(f"no eigenvalue of harmonic {wavenumber} among the {k} of block "
                         f"j = {j} nearest {SHIFT}: is |k m +- j| = {wavenumber} in it?")
    return float(min(found))


@dataclass(frozen=True, eq=False)
class Mode:
    """The critical mode of a block: the lowest eigenvalue (rotation left
    out), and the Eulerian change of W it carries, f = dW - W_x (1 + s)/2 dR
    on the lifted patch, as the Bloch wave's periodic part v on the period's
    points (n_in, n): w' = Re(exp(i j theta) v) (the mass of the pencil)."""

    j: int
    value: complex
    harmonic: int
    f: np.ndarray
    wave: object

    def on(self, theta) -> np.ndarray:
        """w'(s_i, theta) at any theta (n_in, len(theta)): the wave's Fourier
        series, normalised to max |w'| = 1."""
        theta = np.atleast_1d(theta)
        c = self.f @ self.wave.to_coefficients.T                       # (n_in, n)
        e = np.exp(1j * np.outer(self.wave.harmonics, theta))          # (n, len)
        w = (c @ e).real
        return w / np.abs(w).max()


def critical_mode(disc: Discretisation, q, delta: float, j: int, k: int = 6) -> Mode:
    """The lowest mode of block j of the sector state q (rotation left out)."""
    b = block(disc, q, delta, j)
    s = spectrum(b, k)
    r = _rotation_index(disc, q, b, s)
    i = min((i for i in range(s.values.size) if i != r), key=lambda i: s.values[i].real)
    y = b.disc.unpack(s.vectors[:, i])
    wd = b.disc
    moved = carried(wd.n_in, wd.basis.state, wd.problem.x0, on_period(disc, q))
    eulerian = y.W - moved * y.R[None, :]
    return Mode(j, complex(s.values[i]), _dominant(b, s.vectors[:, i]), eulerian,
                b.disc.basis.wave)
