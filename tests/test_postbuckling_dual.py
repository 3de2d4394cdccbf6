"""postbuckling.dual.ZERO: the zero direction of the Jacobian's field blocks."""
import numpy as np
import pytest

from basestates import Problem
from postbuckling.dual import ZERO, Dual, act, materialise, stack
from postbuckling.fvk import Discretisation, Fields, _flat, jacobian, row_blocks


def test_zero_is_the_additive_zero_and_absorbs_linear_operations():
    a = np.arange(6.0).reshape(2, 3)
    assert (a + ZERO) is a and (ZERO + a) is a and (a - ZERO) is a
    np.testing.assert_array_equal(ZERO - a, -a)
    assert ZERO - 0 is ZERO and ZERO + 0.0 is ZERO and ZERO - ZERO is ZERO
    assert a * ZERO is ZERO and ZERO * a is ZERO and ZERO / a is ZERO and -ZERO is ZERO
    assert ZERO[0] is ZERO and act(np.eye(2), ZERO, np.matmul) is ZERO
    with pytest.raises(TypeError):
        a / ZERO                                   # not a linear operation of it
    assert stack([ZERO, ZERO]) is ZERO
    np.testing.assert_array_equal(stack([a, ZERO]), np.stack([a, np.zeros_like(a)]))
    d = stack([Dual(a, np.ones(a.shape + (4,))), ZERO])
    assert d.b.shape == (2, 2, 3) and d.t.shape == (2, 2, 3, 4) and not d.t[1].any()
    np.testing.assert_array_equal(materialise(ZERO, (2, 3)), np.zeros((2, 3)))
    assert materialise(a, (9,)) is a


def test_the_jacobian_with_zero_blocks_is_the_one_with_explicit_zero_directions():
    """Skipping the terms of the directions that do not move costs nothing in
    accuracy: the same columns as with the zero arrays computed through."""
    disc = Discretisation(Problem(nu=0.47, x0=0.32, A=12.0, tau=1.0), 5, 14, 10, 3)
    rng = np.random.default_rng(1)
    q = rng.normal(size=disc.size) * 0.1
    q[-3:] = 6 + 0.3 * np.cos(disc.basis.phi)
    f = disc.unpack(q)
    inner, outer = disc.patches(f.R)
    J = jacobian(disc, q, 2.0)
    start = 0
    for k, patch in enumerate((inner, inner, outer)):
        eye = patch.identity()
        n = eye.shape[-1]
        shapes = [(disc.n_in, 3, n), (disc.n_in, 3, n), (disc.n_out, 3, n)]
        parts = [np.zeros(s) for s in shapes]
        parts[k] = eye
        cols = _flat(row_blocks(disc, f, 2.0, Fields(*parts, None)), n, disc)
        np.testing.assert_array_equal(J[:, start:start + n], cols)
        start += n
