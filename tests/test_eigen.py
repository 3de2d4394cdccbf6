"""Eigen backends: dense QZ, ARPACK shift-invert and SLEPc agree."""
import numpy as np
import pytest

from basestates import Problem, solve
from stability import assemble, eigen, smallest


@pytest.fixture(scope="module")
def pencil():
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    return assemble(st, 7, model="coupled", N=48, full=True)


def lam_min(values):
    return values.real.min()


def test_sparse_matches_dense(pencil):
    d = eigen.solve(pencil.lhs, pencil.rhs, "dense").values
    s = eigen.solve(pencil.lhs, pencil.rhs, "sparse", k=6).values
    assert abs(lam_min(s) - lam_min(d)) < 1e-8 * abs(lam_min(d))


def test_sparse_on_the_unreduced_pencil(pencil):
    """The singular M of the unreduced pencil: shift-invert maps its infinite
    eigenvalues to 0 and still finds the same lambda_min."""
    d = lam_min(eigen.solve(pencil.lhs, pencil.rhs, "dense").values)
    K, M = pencil.full
    s = eigen.solve(K, M, "sparse", k=6).values
    assert abs(lam_min(s) - d) < 1e-7 * abs(d)          # nothing spurious below it


def test_slepc_matches_dense(pencil, slepc):
    d = lam_min(eigen.solve(pencil.lhs, pencil.rhs, "dense").values)
    s = eigen.solve(pencil.lhs, pencil.rhs, "slepc", k=6).values
    assert abs(lam_min(s) - d) < 1e-8 * abs(d)


def test_slepc_on_the_unreduced_pencil(pencil, slepc):
    d = lam_min(eigen.solve(pencil.lhs, pencil.rhs, "dense").values)
    K, M = pencil.full
    s = eigen.solve(K, M, "slepc", k=6).values
    assert abs(lam_min(s) - d) < 1e-7 * abs(d)          # nothing spurious below it


def test_slepc_options_database(pencil, slepc):
    """An option moves the target away from 0: SLEPc then returns the eigenvalue
    nearest that target and not lambda_min.  The option is removed afterwards:
    the next solve finds lambda_min again."""
    dense = np.sort(eigen.solve(pencil.lhs, pencil.rhs, "dense").values.real)
    far = dense[6]
    s = eigen.solve(pencil.lhs, pencil.rhs, "slepc", k=1, options={"eps_target": far}).values
    assert abs(s.real[np.argmin(np.abs(s - far))] - far) < 1e-8 * abs(far)
    assert s.real.min() > dense[0] + 1e-6 * abs(dense[0])
    again = eigen.solve(pencil.lhs, pencil.rhs, "slepc", k=1).values
    assert abs(again.real.min() - dense[0]) < 1e-8 * abs(dense[0])


def test_smallest_through_slepc(slepc):
    st = solve(Problem(nu=0.47, x0=0.3), 16.0)
    a = smallest(st, 7, backend="dense").value
    b = smallest(st, 7, backend="slepc").value
    assert abs(a - b) < 1e-8 * abs(a)


@pytest.fixture
def no_slepc(monkeypatch):
    """Make petsc4py and slepc4py unimportable, as on a machine without them."""
    import builtins
    real = builtins.__import__

    def fake(name, *a, **k):
        if name.startswith(("slepc4py", "petsc4py")):
            raise ImportError(f"No module named {name!r}")
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", fake)


def test_missing_slepc_is_explained(no_slepc):
    with pytest.raises(eigen.SlepcMissing, match="pip install petsc petsc4py slepc slepc4py"):
        eigen.solve(np.eye(3), np.eye(3), "slepc")


@pytest.mark.parametrize("run", ["threshold", "scan", "cli"])
def test_missing_slepc_stops_every_driver_before_computing(no_slepc, run, capsys,
                                                           monkeypatch):
    import basestates
    from basestates import Problem

    def computed(*a, **k):
        raise AssertionError("a base state was computed before the backend was checked")
    monkeypatch.setattr(basestates, "branch", computed)
    monkeypatch.setattr(basestates, "solve", computed)
    from stability import find_threshold
    from stability.scans import scan
    from stability.cli import main
    if run == "cli":
        with pytest.raises(SystemExit) as exc:
            main(["threshold", "--backend", "slepc"])
        assert exc.value.code == 2
        assert "pip install petsc petsc4py slepc slepc4py" in capsys.readouterr().err
        return
    with pytest.raises(eigen.SlepcMissing, match="pip install petsc petsc4py slepc slepc4py"):
        if run == "threshold":
            find_threshold(Problem(), backend="slepc")
        else:
            scan(Problem(), {"tau": [0.0, 0.5]}, backend="slepc", progress=False)


def test_unknown_backend():
    with pytest.raises(ValueError, match="backend"):
        eigen.solve(np.eye(3), np.eye(3), "magma")


def test_drift_ratio_separates_spurious():
    good = np.array([1.0, 2.0, 3.0])
    high = np.array([1.0 + 1e-12, 2.0 + 1e-12, 3.0 - 1e-12, 57.0])
    assert np.all(eigen.drift(good, high) < 1e-10)
    bad = np.array([1.0, 2.0, -40.0])
    # -40 is 41 from its nearest high value 1 and 41 from its one neighbour 1 in
    # the sorted low set: drift exactly 1 (a spurious eigenvalue)
    assert eigen.drift(bad, high)[2] == pytest.approx(1.0, rel=1e-12)
    unsorted = np.array([3.0, 1.0, 2.0])
    assert np.all(eigen.drift(unsorted, high) < 1e-10)
    assert eigen.drift(np.array([2.0, 1.0, -40.0]), high)[2] == pytest.approx(1.0, rel=1e-12)


def test_slepc_sparse_input(pencil, slepc):
    """scipy.sparse input goes through PETSc AIJ and its own LU (reordered for a
    nonzero diagonal)."""
    import scipy.sparse as sp
    d = lam_min(eigen.solve(pencil.lhs, pencil.rhs, "dense").values)
    K, M = pencil.full
    s = eigen.solve(sp.csr_matrix(K), sp.csr_matrix(M), "slepc", k=6).values
    assert abs(s.real[np.argmin(np.abs(s - d))] - d) < 1e-7 * abs(d)
