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
    1e-7 and varies between runs)."""
    r = 1.0 / np.abs(J).max(axis=1)
    c = 1.0 / np.abs(J * r[:, None]).max(axis=0)
    lam = sla.eig(J * r[:, None] * c, M * r[:, None] * c, right=False)
    lam = lam[np.isfinite(lam)]
    return np.sort_complex(lam[np.argsort(np.abs(lam - shift))[:k]])


@pytest.mark.parametrize("shift, given", [(0.0, True), (-0.05, False), (1.0, False)])
def test_the_eigenvalues_nearest_the_shift_are_the_dense_solvers(pencil, shift, given):
    J, M = pencil
    factors = Factors.of(J - shift * M) if given else None
    values, vectors = nearest(J, M, 4, shift, factors)
    assert np.allclose(np.sort_complex(values), _dense(J, M, shift, 4), rtol=1e-9, atol=1e-10)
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
