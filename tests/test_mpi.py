"""A scan on 2 MPI ranks writes the same file as the serial scan."""
from __future__ import annotations

import importlib.util
import shutil
import sys
from pathlib import Path

import pytest

from stability.scans import ScanTable

from scan_helpers import SMALL, csv_without, scan_cli


def _mpiexec():
    here = Path(sys.executable).parent / "mpiexec"
    return str(here) if here.exists() else shutil.which("mpiexec")


pytestmark = [
    pytest.mark.mpi,
    pytest.mark.skipif(importlib.util.find_spec("mpi4py") is None,
                       reason="mpi4py is not installed (pip install mpi4py mpich)"),
    pytest.mark.skipif(_mpiexec() is None,
                       reason="no mpiexec launcher (pip install mpich provides one)"),
]

# 4 points in 2 continuation runs of 2: one run per rank
ARGS = ["--tau", "0,0.15,0.3,0.45", "--chain", "2", *SMALL]


@pytest.mark.parametrize("name", ["scan.csv", "scan.h5"])
def test_two_ranks_equal_serial(tmp_path, name):
    serial, parallel = tmp_path / f"serial_{name}", tmp_path / f"mpi_{name}"
    scan_cli([*ARGS, "--out", str(serial)], tmp_path)
    proc = scan_cli([*ARGS, "--out", str(parallel)], tmp_path,
                    launcher=(_mpiexec(), "-n", "2"))
    assert "(2 MPI ranks)" in proc.stdout          # rank 0 only reports, once
    assert proc.stdout.count("points written") == 1
    a, b = ScanTable.read(serial), ScanTable.read(parallel)
    assert a.same_as(b), a.differences(b)
    assert b.column("continued").tolist() == [False, True, False, True]
    if name.endswith(".csv"):
        assert csv_without(serial) == csv_without(parallel)
