"""stability.scan: grid, table files (CSV / HDF5), interruption and resumption."""
from __future__ import annotations

import math

import numpy as np
import pytest

from basestates import Problem, Sheet
from stability import Settings
from stability.scans import DEFAULT_CHAIN, FILL, ScanTable, grid_points, scan

from scan_helpers import SMALL, csv_without, run, scan_cli

BASE = Problem(nu=0.47, x0=0.32, A=33.5)
FAST = dict(modes=range(5, 10), N=32, N_base=64)

# A scan in a subprocess: JOB FORMAT STOP_AFTER RESUME.  With STOP_AFTER = k > 0
# the progress callback raises KeyboardInterrupt once k rows are written, as a
# Ctrl-C would; the process then exits with 130.
JOB = """
import sys
from basestates import Problem
from stability.scans import scan
out, stop, resume = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
computed = []
def progress(done, total, row):
    computed.append(row)
    if stop and len(computed) >= stop:
        raise KeyboardInterrupt
try:
    scan(Problem(nu=0.47, x0=0.32, A=33.5), {"tau": [0.0, 0.25, 0.5]}, modes=range(5, 10),
         N=32, N_base=64, out=out, resume=resume, progress=progress)
except KeyboardInterrupt:
    print("computed", len(computed)); sys.exit(130)
print("computed", len(computed))
"""


# ------------------------------------------------------------ grid ----

def test_points_last_key_fastest_and_continuation_runs():
    pts = grid_points(BASE, {"nu": [0.3, 0.4], "tau": [0, 0.5, 1, 1.5, 2]}, chain=3)
    assert [(p.problem.nu, p.problem.tau) for p in pts[:3]] == [(0.3, 0), (0.3, 0.5),
                                                               (0.3, 1)]
    assert pts[5].problem.nu == 0.4 and pts[5].problem.tau == 0
    # each line of 5 along tau: runs of 3 and 2; no continuation across nu
    assert [p.previous for p in pts] == [None, 0, 1, None, 3, None, 5, 6, None, 8]
    assert len({p.chain for p in pts}) == 4
    assert [p.previous for p in grid_points(BASE, {"tau": [0, 1, 2]}, chain=1)] == \
        [None, None, None]
    assert DEFAULT_CHAIN >= 2
    assert len(grid_points(BASE, {})) == 1


def test_sheet_points_replace_the_sheet():
    sheet = Sheet.from_material("mold_star_15", h=2.7e-4, a=0.104)
    pts = grid_points(BASE, {"mu": [0.0, 0.32]}, sheet=sheet)
    assert pts[0].problem.tau == 0.0
    assert math.isclose(pts[1].problem.tau, 0.32 * 0.104 * 2.7e-4 / sheet.l_g ** 2)
    assert pts[1].problem.A == sheet.A


@pytest.mark.parametrize("grid, sheet, words", [
    ({"mu": [0, 1]}, None, ["'mu'", "sheet="]),
    ({"tau": [0, 1]}, "sheet", ["'tau'", "SI"]),
    ({"tau": []}, None, ["tau", "empty"]),
    ({"tau": [0, float("nan")]}, None, ["tau", "NaN"]),
    ({"tau": [0, 0]}, None, ["tau", "repeated"]),
    ({"tau": "0:1:3"}, None, ["tau", "sequence"]),
    ({"nu": [0.3, 0.6]}, None, ["nu = 0.6", "Poisson"]),
    ({"tau": [-1.0]}, None, ["tau", ">= 0"]),
    ({"h": [1e-4, -1e-4]}, "sheet", ["h = -0.0001"]),
])
def test_bad_grid_names_the_parameter(grid, sheet, words):
    s = Sheet.from_material("mold_star_15", h=2.7e-4, a=0.104) if sheet else None
    with pytest.raises(ValueError) as err:
        scan(BASE, grid, sheet=s, progress=False, **FAST)
    for w in words:
        assert w in str(err.value)


@pytest.mark.parametrize("kw, word", [
    (dict(model="nope"), "model"), (dict(backend="qz"), "backend"),
    (dict(modes=[1, 2, 3]), "modes"), (dict(N=4), "N = 4"), (dict(chain=0), "chain"),
    (dict(resume=True), "out="), (dict(out="table.txt"), "*.csv"),
    (dict(N_base=11), "N_base = 11"),
])
def test_bad_settings_are_rejected_before_computing(kw, word, tmp_path):
    args = dict(FAST, progress=False)
    args.update(kw)
    with pytest.raises(ValueError, match=None) as err:
        scan(BASE, {"tau": [0, 1]}, **args)
    assert word in str(err.value)


def test_existing_file_needs_resume_or_overwrite(tmp_path):
    out = tmp_path / "scan.csv"
    out.write_text("something\n")
    with pytest.raises(FileExistsError, match="resume"):
        scan(BASE, {"tau": [0, 1]}, out=out, progress=False, **FAST)


# ----------------------------------------------------------- table ----

def _table(kind="problem") -> ScanTable:
    """A table with a mode proved stable, a failed point, a mode not computed
    and A = inf."""
    cols = ("tau", "A", "nu", "x0", "m", "d_w_over_h", "m_continuous", "R_over_lg",
            "d_w_m6", "d_w_m7", "modes_computed", "stable_to_over_h", "converged", "edge",
            "drift", "resolution_change", "continued", "error", "backend", "model", "N",
            "N_base", "seconds")
    types = ("float",) * 4 + ("int",) + ("float",) * 5 + ("str", "float") + (
        "bool", "bool", "float", "float", "bool", "str", "str", "str", "int", "int", "float")
    rows = [(0.0, math.inf, 0.47, 0.3, 7, 16.3, 6.9, 11.8, None, 16.3, "6,7", 26.0, True,
             False, 1e-7, 1e-7, False, "", "dense", "coupled", 32, 64, 0.5),
            (0.5, math.inf, 0.47, 0.3, None, None, None, None, None, None, "", None, False,
             False, None, None, True, "NewtonError: no convergence, at d/h = 3", "dense",
             "coupled", 32, 64, 0.25),
            (1.0, math.inf, 0.47, 0.3, 7, 17.0, 7.1, 12.0, None, 17.0, "7", None, True,
             False, 1e-7, 1e-7, True, "", "dense", "coupled", 32, 64, 0.5)]
    return ScanTable(columns=cols, types=types, rows=tuple(rows),
                     grid=(("tau", (0.0, 0.5, 1.0)),),
                     fixed=(("nu", 0.47), ("x0", 0.3), ("A", math.inf),
                            ("outer", "sliding"), ("gravity", 1.0)),
                     kind=kind, settings=Settings(N=32, N_base=64, modes=(6, 7)), chain=4,
                     version="0.1.0")


@pytest.mark.parametrize("name", ["t.csv", "t.h5"])
def test_table_round_trip_without_nan(tmp_path, name):
    t = _table()
    path = tmp_path / name
    t.write(path)
    back = ScanTable.read(path)
    assert back.same_as(t, ignore=()), back.differences(t, ignore=())
    assert back.rows == t.rows
    if name.endswith(".csv"):
        text = path.read_text()
        data = [line for line in text.splitlines() if not line.startswith("#")]
        assert not any("nan" in line.lower() for line in data)
        assert '0.0,inf,0.47,0.3,7,16.3,6.9,11.8,,16.3,"6,7",26.0,True' in text
    d = back.column("d_w_m6")
    assert np.isnan(d).all() and back.column("m").dtype == float
    assert back.column("m", masked=True).mask.tolist() == [False, True, False]
    # stable: proved (row 0, mode 6); not: unstable, failed (row 1), not computed (row 2)
    assert back.stable().tolist() == [[True, False], [False, False], [False, False]]
    assert back.computed().tolist() == [[True, True], [False, False], [False, True]]


def test_hdf5_layout_fill_mask_stable(tmp_path):
    h5py = pytest.importorskip("h5py")
    path = tmp_path / "t.h5"
    _table().to_hdf5(path)
    with h5py.File(path, "r") as f:
        assert f.attrs["toolkit_version"] == "0.1.0" and "never NaN" in f.attrs["description"]
        assert f["table/d_w_m6"].attrs["fill_value"] == FILL
        assert f["table/d_w_m6"][()].tolist() == [FILL, FILL, FILL]
        assert f["mask/d_w_m6"][()].tolist() == [True, True, True]
        assert f["stable"][()].tolist() == [[True, False], [False, False], [False, False]]
        assert [s.decode() if isinstance(s, bytes) else s
                for s in f["table/modes_computed"][()]] == ["6,7", "", "7"]
        assert f["modes"][()].tolist() == [6, 7]
        assert f["grid/tau"][()].tolist() == [0.0, 0.5, 1.0]
        for name in f["table"]:
            data = f["table"][name][()]
            if data.dtype.kind == "f":
                assert not np.isnan(data).any(), name


def test_csv_reader_drops_a_partly_written_last_line(tmp_path):
    path = tmp_path / "t.csv"
    _table().to_csv(path)
    with open(path, "a") as fh:
        fh.write("1.5,inf,0.47,0.3,7,16")
    assert len(ScanTable.read(path)) == 3


def test_same_as_ignores_only_timing():
    t = _table()
    slower = t.with_rows([r[:-1] + (99.0,) for r in t.rows])
    assert t.same_as(slower) and not t.same_as(slower, ignore=())
    other = t.with_rows([(0.0,) + t.rows[0][1:], (0.75,) + t.rows[1][1:], t.rows[2]])
    assert "row 1 column tau" in " ".join(t.differences(other))


# ----------------------------------------------- interrupt + resume ----

@pytest.mark.parametrize("name", ["scan.csv", "scan.h5"])
def test_interrupted_then_resumed_equals_uninterrupted(tmp_path, name):
    full, part = tmp_path / f"full_{name}", tmp_path / f"part_{name}"
    run(["-c", JOB, str(full), "0", "0"], tmp_path)
    stopped = run(["-c", JOB, str(part), "1", "0"], tmp_path, check=False)
    assert stopped.returncode == 130 and "computed 1" in stopped.stdout
    partial = ScanTable.read(part)               # a valid partial file
    assert len(partial) == 1 and partial.column("tau").tolist() == [0.0]
    resumed = run(["-c", JOB, str(part), "0", "1"], tmp_path)
    assert "computed 2" in resumed.stdout        # nothing recomputed
    a, b = ScanTable.read(full), ScanTable.read(part)
    assert a.same_as(b), a.differences(b)        # every column but seconds, bit for bit
    assert b.row(0)["seconds"] == partial.row(0)["seconds"]
    assert b.column("continued").tolist() == [False, True, True]
    assert b.column("error").tolist() == ["", "", ""]
    assert b.column("converged").all()
    assert (np.diff(b.column("d_w_over_h")) > 0).all()   # friction delays wrinkling
    if name.endswith(".csv"):
        assert csv_without(full) == csv_without(part)


def test_resume_refuses_other_settings(tmp_path):
    path = tmp_path / "t.csv"
    t = _table()
    t.to_csv(path)
    with pytest.raises(ValueError, match="N_base"):
        scan(Problem(nu=0.47, x0=0.3), {"tau": [0.0, 0.5]}, out=path, resume=True,
             modes=(6, 7), N=32, N_base=96, progress=False)


# ---------------------------------------------------------------- CLI ----

def test_cli_sheet_scan_has_d_w_in_metres(tmp_path):
    out = tmp_path / "mu.h5"
    proc = scan_cli(["--material", "mold_star_15", "--h", "2.7e-4", "--a", "0.104",
                     "--mu", "0,0.1", "--modes", "5:9", "--N", "32", "--N-base", "64",
                     "--no-progress", "--out", str(out)], tmp_path)
    assert "2 points written" in proc.stdout
    t = ScanTable.read(out)
    assert t.kind == "sheet" and t.keys == ("mu",)
    assert t.column("mu").tolist() == [0.0, 0.1]
    h = dict(t.fixed)["h"]
    np.testing.assert_allclose(t.column("d_w"), t.column("d_w_over_h") * h, rtol=1e-15)
    assert (t.column("d_w") > 3e-3).all() and (t.column("d_w") < 6e-3).all()  # ~4.4 mm
    assert t.column("tau")[1] > 0 and t.column("continued").tolist() == [False, True]


@pytest.mark.parametrize("argv, words", [
    (["--tau", "0:2:x"], ["--tau", "start:stop:count"]),
    (["--tau", "0:2:0"], ["--tau", "count"]),
    (["--mu", "0:1:3"], ["--mu", "sheet"]),
    (["--material", "mold_star_15", "--h", "1e-4", "--a", "0.1", "--tau", "0,1"],
     ["--tau", "--mu"]),
    (["--tau", "0,1", "--resume"], ["--resume", "--out"]),
    (["--tau", "0,1", "--out", "x.txt"], ["x.txt", ".csv"]),
    (["--nu", "0.3,0.7"], ["nu = 0.7"]),
])
def test_cli_bad_input_names_the_parameter(argv, words, capsys):
    from stability.cli import main
    with pytest.raises(SystemExit) as err:
        main(["scan", *SMALL, *argv])
    assert err.value.code == 2
    msg = capsys.readouterr().err
    for w in words:
        assert w in msg


def test_cli_help_is_complete(capsys):
    from stability.cli import main
    for cmd in ("scan", "fit"):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
    text = capsys.readouterr().out
    for opt in ("--tau", "--a-over-lg", "--nu", "--x0", "--mu", "--out", "--resume",
                "--chain", "--modes", "--N-base", "--tau-max", "--json", "mpiexec"):
        assert opt in text, opt


def test_unchecked_scan_rows_leave_the_checks_empty(tmp_path):
    """check=False: converged, drift and resolution_change are empty cells (None),
    and stay so through the file."""
    out = tmp_path / "t.csv"
    t = scan(BASE, {"tau": [0.0]}, out=out, progress=False, check=False, **FAST)
    r = t.row(0)
    assert r["error"] == "" and r["m"] in (6, 7, 8)
    assert r["converged"] is None and r["drift"] is None and r["resolution_change"] is None
    assert ScanTable.read(out).rows == t.rows
    assert ScanTable.read(out).settings == t.settings and t.settings.check is False
    line = [x for x in out.read_text().splitlines() if not x.startswith("#")][1]
    assert ",,,False," in line           # converged, drift, resolution_change empty; continued


def test_scan_metadata_writes_infinity_as_inf(tmp_path):
    out = tmp_path / "t.csv"
    _table().to_csv(out)
    meta = [x for x in out.read_text().splitlines() if x.startswith("# meta: ")][0]
    assert '["A", "inf"]' in meta
