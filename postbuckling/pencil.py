"""The stability pencil of a 2-D state: J y = lambda M y, and its eigenvalues nearest a shift.

The linear toolkit's pencil (docs/derivation.md section 4) carried to the
2-D discretisation: J the Jacobian of the discrete equations at fixed lift,
M the collocated Eulerian change of W on the W-equation rows,

    M y = (l / 2)^4 P (dW - W_x (1 + s) / 2 dR),

the change of W at fixed s less what moving the detachment line carries
along (x = x0 + l (1 + s) / 2, l = R - x0).  Only the W rows carry mass, so
the pencil's finite eigenvalues are those of modes with a W: a change of
the Airy function alone has M y = 0 and an infinite eigenvalue, which the
shift-invert transformation below maps to zero and never returns.  That is
why the lowest eigenvalues are a reliable stability test where the sign of
det J is not: on large grids J's smallest singular values, set by such
Airy-dominated directions, are at the rounding floor of its norm
(docs/postbuckling.md section 6).

Used for the sector (:mod:`postbuckling.sector`, the state's own grid) and
for each Bloch block (:mod:`postbuckling.bloch`, the period's grid): the
same mass, the same transformation.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from pathfollow import Factors

from .fvk import Fields, projection
from .mapped import Patch

__all__ = ["SHIFT", "carried", "mass", "nearest", "shifted_factors"]

#: the shift of the transformation, just below zero: at a singular J (a
#: bifurcation, an event being located, block 0's rotation) an LU at
#: exactly zero loses the spectrum around it (docs/postbuckling.md
#: sections 6 and 7)
SHIFT = -0.05


def carried(n_in: int, basis, x0: float, f: Fields) -> np.ndarray:
    """W_x (1 + s) / 2 at the lifted patch's nodes (n_in, n_theta): the change
    of W at fixed s that moving the detachment line by dR = 1 carries along;
    the Eulerian change is dW - carried dR.  ``basis``: the angular basis of
    the state's values ``f`` (the sector's, or the period's)."""
    inner = Patch(n_in, basis, np.full(len(f.R), x0), f.R)
    return inner.dx(f.W) * (1 + inner.s[:, None]) / 2


def mass(disc, basis, f: Fields) -> sp.csr_matrix:
    """M (disc.size, disc.size), sparse: (l / 2)^4 P (dW - carried dR) on the
    W-equation rows of ``disc`` (module docstring), for the state's values
    ``f`` on the angular points of ``basis``; zero elsewhere."""
    n, t = disc.n_in, disc.n_theta
    P = projection(n)
    sc = ((f.R - disc.problem.x0) / 2) ** 4
    rows = (n - 4) * t
    start = sum(disc.sizes[:3])
    on_w = sp.kron(P, sp.diags(sc))                                   # (rows, n t)
    on_r = -np.einsum("ik,kt,tu->itu", P, carried(n, basis, disc.problem.x0, f),
                      np.diag(sc)).reshape(rows, t)
    M = sp.hstack([on_w, sp.csr_matrix((rows, start - n * t)), sp.csr_matrix(on_r)])
    return sp.vstack([M, sp.csr_matrix((disc.size - rows, disc.size))], format="csr")


def shifted_factors(J, M, shift: float) -> Factors:
    """The equilibrated LU factors of J - shift M (M dense or sparse), built
    once in the order LAPACK factors in place."""
    Ms = sp.csr_matrix(M)
    A = np.array(J, dtype=np.result_type(J.dtype, Ms.dtype, float), order="F")
    C = Ms.tocoo()                                       # no duplicate entries: a plain update
    A[C.row, C.col] -= shift * C.data
    return Factors.of(A, overwrite=True)


def nearest(J, M, k: int, shift: float, factors: Factors | None = None,
            tol: float = 1e-13) -> tuple:
    """(values, vectors): the k eigenvalues of J y = lambda M y (M dense or
    sparse) nearest
    ``shift`` and their eigenvectors, by shift-invert: ARPACK's largest
    theta of (J - shift M)^(-1) M v = theta v, lambda = shift + 1 / theta, on
    the equilibrated LU (:class:`pathfollow.Factors`), from a fixed start
    vector (the same eigenvectors on every run).  ``factors``: that LU
    when the caller has it (then J is not used: None will do)."""
    n = M.shape[0]
    Ms = sp.csr_matrix(M)
    if factors is None:
        factors = shifted_factors(J, Ms, shift)
    dtype = np.result_type(factors.lu[0].dtype, complex)
    op = spla.LinearOperator((n, n), matvec=lambda v: factors.solve(Ms @ v), dtype=dtype)
    v0 = np.random.default_rng(0).standard_normal(n)      # ARPACK's start: reproducible
    theta, vecs = spla.eigs(op, k=min(k, n - 2), which="LM", tol=tol, maxiter=50 * n, v0=v0)
    return shift + 1.0 / theta, vecs
