"""postbuckling.pencil: the shift-invert eigenvalues nearest a shift against
a dense generalised eigensolver of the same pencil, with and without the
caller's LU."""
import numpy as np
import pytest
import scipy.linalg as sla

from basestates import Problem
from pathfollow import Factors
from postbuckling.axisymmetric import axisymmetric_branch, spread
from postbuckling.fvk import Discretisation, jacobian
from postbuckling.pencil import mass, nearest

FIG2 = Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0)


@pytest.fixture(scope="module")
def pencil():
    disc = Discretisation(FIG2, 7, 24, 12, 3, False)
    d = 14.0
    q = spread(disc, axisymmetric_branch(disc.with_theta(1), [d])[0].q)
    J = jacobian(disc, q, d)
    return J, mass(disc, disc.basis, disc.unpack(q)).toarray()


def _dense(J, M, shift, k):
    """QZ on the pencil equilibrated as Factors does (the same eigenvalues;
    on the raw pencil, whose rows span ten orders of magnitude, QZ is off by
    1e-7 and varies between runs): the k eigenvalues nearest the shift and
    the bound eps kappa of each one's rounding, kappa its condition number
    ||y|| ||x|| (||A|| + |lambda| ||B||) / |y^H B x| in the equilibrated
    pencil (x, y its right and left vectors; 4e6 .. 3e8 here)."""
    r = 1.0 / np.abs(J).max(axis=1)
    c = 1.0 / np.abs(J * r[:, None]).max(axis=0)
    A, B = J * r[:, None] * c, M * r[:, None] * c
    lam, left, right = sla.eig(A, B, left=True, right=True)
    keep = np.isfinite(lam)
    lam, left, right = lam[keep], left[:, keep], right[:, keep]
    pick = np.argsort(np.abs(lam - shift))[:k]
    pick = pick[np.argsort(lam[pick].real)]
    norms = np.linalg.norm(A, 2), np.linalg.norm(B, 2)
    kappa = [np.linalg.norm(right[:, i]) * np.linalg.norm(left[:, i])
             * (norms[0] + abs(lam[i]) * norms[1]) / abs(left[:, i].conj() @ B @ right[:, i])
             for i in pick]
    return lam[pick], np.finfo(float).eps * np.array(kappa)


@pytest.mark.parametrize("shift, given", [(0.0, True), (-0.05, False), (1.0, False)])
def test_the_eigenvalues_nearest_the_shift_are_the_dense_solvers(pencil, shift, given):
    J, M = pencil
    factors = Factors.of(J - shift * M) if given else None
    values, vectors = nearest(J, M, 4, shift, factors)
    exact, bound = _dense(J, M, shift, 4)
    # both solvers are backward stable: each eigenvalue agrees to its rounding bound
    assert np.all(np.abs(np.sort_complex(values) - exact) <= bound), (values, exact, bound)
    again, _ = nearest(J, M, 4, shift, factors)
    assert np.array_equal(again, values)                  # a fixed start: reproducible


def test_a_direction_without_w_has_no_mass(pencil):
    """M is zero off the W-equation rows and on the Airy columns: an Airy-only
    change has an infinite eigenvalue, never among those nearest a shift."""
    J, M = pencil
    disc = Discretisation(FIG2, 7, 24, 12, 3, False)
    n_w, n_p, n_o, _ = disc.sizes
    assert not M[(disc.n_in - 4) * 3:].any()
    assert not M[:, n_w:n_w + n_p + n_o].any()
    assert np.abs(M[:, :n_w]).max() > 0 and np.abs(M[:, n_w + n_p + n_o:]).max() > 0
