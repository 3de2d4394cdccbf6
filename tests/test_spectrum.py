"""lambda_min with spurious-mode rejection (stability.spectrum)."""
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import iv, ivp, jv, jvp

from basestates import Problem, solve
from stability import Profile, assemble, eigen, smallest
from stability.spectrum import MODE_TAIL_TOL


def compressed_disk_eigenvalue(m):
    """lambda of L_m^2 f + L_m f = lambda f on the clamped unit disk (uniform
    compression sigma = -1), independently: f = J_m(a r) + c I_m(b r) with
    lambda = a^4 - a^2 = b^4 + b^2 and f(1) = f'(1) = 0."""
    def b(a):
        return np.sqrt((-1.0 + np.sqrt(1.0 + 4.0 * (a ** 4 - a ** 2))) / 2.0)

    def det(a):
        return jv(m, a) * b(a) * ivp(m, b(a)) - a * jvp(m, a) * iv(m, b(a))
    a = np.linspace(1.5, 12.0, 3000)
    v = det(a)
    i = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))[0]
    root = brentq(det, a[i], a[i + 1], xtol=1e-15)
    return root ** 4 - root ** 2


@pytest.mark.parametrize("m", [2, 3, 5])
def test_disk_mode_is_resolved_on_its_whole_grid(m):
    """A disk is solved on [-X, X] with 2N points; the tail test reads both
    halves (it used to read one half as if it were a grid and reject the
    converged lambda = 1187.0033 of m = 2 at N = 16)."""
    disk = Profile(np.linspace(0.0, 1.0, 3), -1.0, -1.0)
    pair = smallest(disk, m, model="paper", N=16)
    exact = compressed_disk_eigenvalue(m)
    assert pair.rejected == 0 and pair.tail < MODE_TAIL_TOL
    assert abs(pair.value / exact - 1) < 1e-8
    assert 0.0 < pair.x[0] < 0.1 and pair.x.size == pair.f.size == 16   # the half x > 0


def test_disk_m2_value_quoted_in_the_issue():
    disk = Profile(np.linspace(0.0, 1.0, 3), -1.0, -1.0)
    assert abs(smallest(disk, 2, model="paper", N=16).value - 1187.0033) < 1e-4


def test_spurious_eigenvalues_are_rejected_and_counted():
    """At low N the smallest eigenvalues of the pencil are unresolved: they are
    skipped (and counted) and the resolved one agrees with a fine grid."""
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    P = assemble(st, 7, N=16)
    spec = eigen.solve(P.lhs, P.rhs)
    tails = np.array([P.tail(v) for v in spec.vectors.T])
    pair = smallest(st, 7, N=16)
    assert pair.rejected == int(np.argmax(tails < MODE_TAIL_TOL)) >= 1
    assert spec.values.real[0] < pair.value          # the rejected one was smaller
    fine = smallest(st, 7, N=40).value
    assert abs(pair.value - fine) < 1e-5 * abs(fine)
    with pytest.raises(RuntimeError, match="no resolved eigenvalue.*raise N"):
        smallest(st, 7, N=12)
