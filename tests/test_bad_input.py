"""Bad input, files and exit codes, class by class (every command line of the toolkit).

Each case runs a command line in-process and asserts its exit code and that
the message names the parameter (or the file).  Exit codes: 0 done, 1
computed but not converged / failed points, 2 refused before computing, 3
the output could not be written (the result is printed instead), 130
interrupted.
"""
from __future__ import annotations

import json
import os

import math
import re

import numpy as np
import pytest

import basestates as bs
from basestates import Problem, slip_onset
from basestates.cli import main as bs_main
from stability import Profile, Settings, find_threshold, load_multiplier
from stability.cli import main as st_main
from stability.scans import ScanTable, scan

from cli_helpers import run

FAST = ["--modes", "6:8", "--N", "24", "--N-base", "64"]
SHEET = ["--material", "mold_star_15", "--h", "2.7e-4", "--a", "0.104"]


# ------------------------------------------------------ out-of-range physics ----

# an option that would not apply is refused by name (one rule, basestates.arguments)
@pytest.mark.parametrize("main, argv, words", [
    (st_main, ["threshold", "--a-over-lg", "33.5", "--mu", "0.3"],
     ["--mu 0.3 is an SI sheet parameter", "needs a sheet", "--tau"]),
    (st_main, ["threshold", "--h", "2.7e-4", "--a", "0.104", "--rho", "1200"],
     ["--h 0.00027, --a 0.104, --rho 1200 are SI sheet parameters"]),   # forgot --E
    (st_main, ["threshold", "--r-ind", "1e-3"], ["--r-ind 0.001 is an SI sheet parameter"]),
    (st_main, ["map", "--d-range", "12:20:3", "--g", "9.81", "--out", "/tmp/never_map.png"],
     ["--g 9.81 is an SI sheet parameter"]),
    (bs_main, ["--d-over-h", "15", "--outer", "clamped", "--a-over-lg", "5"],
     ["--outer clamped", "--a-over-lg would not apply"]),
    (bs_main, ["--d-over-h", "15", "--outer", "clamped", "--tau", "1", "--slip", "partial"],
     ["--tau, --slip would not apply"]),
    (bs_main, ["--d-over-h", "4", "--mu", "0.3"], ["--mu 0.3 is an SI sheet parameter"]),
])
def test_an_option_that_would_not_apply_is_refused(main, argv, words, capsys):
    code, _, err = run(main, argv, capsys)
    assert code == 2
    for w in words:
        assert w in err


def test_the_2d_solver_slip_option_applies(capsys):
    """--slip decides the lifts below d*: refused by default (partial slip on
    loading), taken with the complete-slip equations under --slip complete."""
    from postbuckling.cli import main as pb_main
    argv = ["axisymmetric", "--d-over-h", "5", "--nu", "0.47", "--x0", "0.32",
            "--a-over-lg", "33.5", "--tau", "2", "--json"]
    code, _, err = run(pb_main, argv, capsys)
    assert code == 2 and "below the slip onset" in err and "--slip complete" in err
    d_star = float(re.search(r"d\*/h = ([0-9.]+)", err).group(1))
    assert d_star == pytest.approx(slip_onset(Problem(nu=0.47, x0=0.32, A=33.5, tau=2.0)),
                                   rel=1e-4)
    code, out, _ = run(pb_main, argv + ["--slip", "complete"], capsys)
    assert code == 0 and '"converged": true' in out


@pytest.mark.parametrize("main, argv, words", [
    (bs_main, ["--d-over-h", "4", "--nu", "0.7"], ["nu = 0.7", "(-1, 0.5]"]),
    (bs_main, ["--d-over-h", "4", "--nu", "-1"], ["nu = -1.0"]),
    (bs_main, ["--d-over-h", "4", *SHEET[:2], "--h", "0", "--a", "0.1"], ["h = 0.0", "positive"]),
    (bs_main, ["--d-over-h", "4", *SHEET[:2], "--h", "-2.7e-4", "--a", "0.1"],
     ["h = -0.00027"]),                                  # a negative value after a space
    (bs_main, ["--d-over-h", "4", "--x0", "0.3", "--a-over-lg", "0.2"],
     ["A = a / l_g = 0.2", "wider than the sheet"]),
    (bs_main, ["--d-over-h", "4", *SHEET, "--r-ind", "0.2"], ["r_ind = 0.2", "a = 0.104"]),
    (bs_main, ["--d-over-h", "4", "--x0", "0"], ["x0", "x0 = 0.1"]),
    (bs_main, ["--d-over-h", "4", "--tau", "inf"], ["tau = inf", "finite"]),
    (bs_main, ["--d-over-h", "-3"], ["delta = d/h = -3.0"]),
    (bs_main, ["--d", "1e-3"], ["--d", "needs a sheet"]),
    (bs_main, ["--d-over-h", "4", "--N", "1"], ["N = 1", "at least 12"]),
    (bs_main, ["--d-over-h", "4", "--N", "2000"], ["N = 2000", "at most 1024"]),
    (st_main, ["threshold", *SHEET, "--mu", "-0.1"], ["mu = -0.1"]),
])
def test_physics_refused_by_name(main, argv, words, capsys):
    code, _, err = run(main, argv, capsys)
    assert code == 2
    for w in words:
        assert w in err


# ------------------------------------------------------------- options ----

@pytest.mark.parametrize("argv, words", [
    (["threshold", *SHEET, "--tau", "1"], ["--tau", "cannot be combined with a sheet"]),
    (["threshold", *SHEET, "--a-over-lg", "20", "--x0", "0.1"], ["--x0", "--a-over-lg"]),
    (["threshold", "--modes", "7,7,8"], ["m = 7", "more than once"]),
    (["threshold", "--modes", "7.5,8"], ["--modes", "7.5,8"]),
    (["threshold", "--modes", "9:6"], ["--modes", "below the first"]),
    (["threshold", "--modes", "1:5"], ["m = 1", "model='paper'"]),
    (["threshold", "--N", "5000"], ["N = 5000", "at most 256", "O(N^3)"]),
    (["threshold", "--N", "6"], ["N = 6", ">= 10"]),
    (["threshold", "--N-base", "5"], ["N_base = 5", ">= 12"]),
    (["threshold", "--N-base", "5000"], ["N_base = 5000", "at most 1024"]),
    (["scan", "--tau", "0:2:1", *FAST], ["--tau", "count 1 must be >= 2"]),
    (["scan", "--tau", "0,nan", *FAST], ["--tau", "NaN"]),
    (["scan", "--tau", "0,1", "--retry-failed", *FAST], ["--retry-failed", "--resume"]),
    (["threshold", "--tau", "1e-310", "--a-over-lg", "33.5"], ["tau = 1e-310", "subnormal"]),
    (["scan", "--tau", "0:1:100000000", *FAST], ["--tau", "count 100000000 exceeds 10000"]),
    (["threshold", "--modes", "2:100000000"], ["--modes", "at most 10000"]),
    (["scan", "--tau", ",".join(["0.5"] * 10001), *FAST], ["--tau", "10001 values"]),
    (["scan", "--tau", "0:1:1000", "--a-over-lg", "1:100:1000", *FAST],
     ["1000000 points (1000 x 1000)", "at most 100000", "split the scan"]),
    (["threshold", "--x0", "4e-320"], ["x0 (r_ind / l_g) = 4e-320", "subnormal"]),
    (["scan", "--tau", "0,1", "--resume", "--overwrite", "--out", "s.csv", *FAST],
     ["--resume continues FILE, --overwrite replaces it"]),
    (["map", "--d-range", "5:2:4", "--out", "x.png"], ["--d-range", "0 < start < stop"]),
])
def test_options_refused_by_name(argv, words, capsys):
    code, _, err = run(st_main, argv, capsys)
    assert code == 2
    for w in words:
        assert w in err


@pytest.mark.parametrize("kw, exc, words", [
    (dict(ratio=1.0), ValueError, ["ratio = 1.0", "> 1"]),
    (dict(modes=[6.0, 7.0]), ValueError, ["m = 6.0", "not an integer"]),
    (dict(modes=["6", "7"]), ValueError, ["m = '6'"]),
    (dict(N_base=11), ValueError, ["N_base = 11", ">= 12"]),
    (dict(N_mode=32), TypeError, ["unknown setting", "N_mode"]),
])
def test_api_settings_refused_by_name(kw, exc, words):
    with pytest.raises(exc) as err:
        find_threshold(Problem(), **kw)
    for w in words:
        assert w in str(err.value)


@pytest.mark.parametrize("call, exc, words", [
    (lambda: find_threshold({"nu": 0.47}), TypeError, ["basestates.Problem", "dict"]),
    (lambda: scan({"nu": 0.47}, {"tau": [0, 1]}, progress=False), TypeError, ["Problem"]),
    (lambda: Problem(nu="0.47"), ValueError, ["nu = '0.47'", "number"]),
    (lambda: Problem(tau=float("inf")), ValueError, ["tau = inf", "finite"]),
    (lambda: Profile([0.3, np.nan, 1.0], -1.0, -1.0), ValueError, ["Profile.x", "NaN or inf"]),
    (lambda: Profile([0.3, np.inf], -1.0, -1.0), ValueError, ["Profile.x", "non-finite"]),
    (lambda: Profile([0.3, 0.5, 1.0, 2.0], [1.0, 2.0, 3.0], -1.0), ValueError,
     ["Profile.sigma_rr", "3 values for 4 points"]),
    (lambda: Profile([0.3, 1.0], -1.0, -1.0, nu=0.7), ValueError, ["Profile.nu = 0.7"]),
    (lambda: find_threshold(Problem(), guess=5), ValueError, ["guess = 5", "give (d/h, m)"]),
    (lambda: find_threshold(Problem(), guess=(-3, 7)), ValueError, ["guess = (-3, 7)"]),
    (lambda: find_threshold(Problem(), guess=("a", 7)), ValueError, ["guess = ('a', 7)"]),
    (lambda: find_threshold(Problem(), guess=(16.8, math.inf)), ValueError, ["guess = (16.8"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, A=2.0), ValueError,
     ["Profile.A = 2.0", "exceed the profile's end x[-1] = 3"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, A=-3), ValueError, ["Profile.A = -3"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, A="5"), ValueError, ["Profile.A = '5'"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, A=9.0, slip_front=2.0), ValueError,
     ["Profile.slip_front = 2.0", "x[-1] = 3 < x* < A = 9"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, A=9.0, slip_front=12.0), ValueError,
     ["Profile.slip_front = 12.0"]),
    (lambda: Profile([0.3, 1.0, 3.0], -1.0, -1.0, slip_front=math.nan), ValueError,
     ["Profile.slip_front = nan"]),
])
def test_api_input_refused_by_name(call, exc, words):
    with pytest.raises(exc) as err:
        call()
    for w in words:
        assert w in str(err.value)


def test_huge_sheet_is_the_infinite_sheet(capsys):
    """a/l_g = 1e12 or 1e300 (overflow and a singular edge condition before):
    the edge's weight is below rounding, the threshold is that of a/l_g = inf."""
    outs = []
    for A in ("1e300", "1e12", "inf"):
        code, out, _ = run(st_main, ["threshold", "--a-over-lg", A, *FAST, "--no-check",
                                     "--json"], capsys)
        assert code == 0
        outs.append(json.loads(out))
    assert outs[0]["d_w_over_h"] == outs[1]["d_w_over_h"] == outs[2]["d_w_over_h"]
    assert outs[0]["A"] == 1e300 and outs[2]["A"] == "inf"


# --------------------------------------------------- silently wrong answers ----

@pytest.mark.parametrize("backend", ["dense", "sparse"])
@pytest.mark.parametrize("sigma_rr", [1.0, [1.0, -0.5, 1.0]])
def test_load_multiplier_refuses_a_field_that_does_not_buckle(backend, sigma_rr):
    """In tension (or nearly so) every backend refuses; the dense QZ used to
    return a spurious Lambda growing like N^4."""
    p = Profile(np.linspace(0.3, 2.0, 3), sigma_rr, 2.0)
    for N in (16, 32):
        with pytest.raises(ValueError, match="m = 3: no positive load multiplier"):
            load_multiplier(p, 3, backend=backend, N=N)


@pytest.mark.parametrize("backend", ["dense", "sparse"])
def test_load_multiplier_agrees_across_backends_where_it_buckles(backend):
    p = Profile(np.linspace(0.3, 2.0, 3), -1.0, [0.5, -1.0, -2.0])
    ref = load_multiplier(p, 3, backend="dense", N=32)
    assert abs(load_multiplier(p, 3, backend=backend, N=24) / ref - 1) < 1e-6


# ------------------------------------------------------------------ files ----

@pytest.mark.parametrize("main, argv, name", [
    (st_main, ["threshold", *FAST, "--no-check", "--out"], "t.json"),
    (bs_main, ["--d-over-h", "4", "--out"], "p.csv"),
    (st_main, ["map", "--d-range", "12:20:3", *FAST, "--out"], "m.png"),
    (st_main, ["map", "--d-range", "12:20:3", *FAST, "--out", "new.png", "--data"], "d.npz"),
])
def test_existing_file_is_never_overwritten_without_overwrite(main, argv, name, tmp_path,
                                                               capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)          # the relative --out new.png lands here, not in the repo
    path = tmp_path / name
    path.write_bytes(b"precious")
    code, _, err = run(main, [*argv, str(path)], capsys)
    assert code == 2 and "exists" in err and "--overwrite" in err
    assert path.read_bytes() == b"precious" and not (tmp_path / "new.png").exists()
    code, _, _ = run(main, [*argv, str(path), "--overwrite"], capsys)
    assert code == 0 and path.read_bytes() != b"precious"
    if "new.png" in argv:                # the figure of the --data case was written too
        assert (tmp_path / "new.png").stat().st_size > 0


@pytest.mark.parametrize("main, argv, name, words", [
    (st_main, ["threshold", "--out"], "missing/t.json", ["does not exist"]),
    (bs_main, ["--d-over-h", "4", "--out"], "missing/p.csv", ["does not exist"]),
    (st_main, ["map", "--out"], "missing/m.png", ["does not exist"]),
    (st_main, ["scan", "--tau", "0,1", *FAST, "--out"], "missing/s.csv", ["does not exist"]),
    (st_main, ["threshold", "--out"], "t.txt", ["*.json"]),
    (bs_main, ["--d-over-h", "4", "--out"], "p.json", ["*.csv"]),
    (st_main, ["map", "--out"], "m.svg", ["*.png or *.pdf"]),
    (st_main, ["map", "--out", "m.png", "--data"], "d.txt", ["--data", "*.npz"]),
    (st_main, ["scan", "--tau", "0,1", *FAST, "--out"], "s.txt", ["*.csv or *.h5"]),
    (st_main, ["threshold", "--out"], "..", ["is a directory"]),
])
def test_unwritable_output_is_refused_before_computing(main, argv, name, words, tmp_path,
                                                       capsys, monkeypatch):
    import basestates
    monkeypatch.chdir(tmp_path)

    def computed(*a, **k):
        raise AssertionError("computed before the output was checked")
    monkeypatch.setattr(basestates, "branch", computed)
    code, _, err = run(main, [*argv, name], capsys)
    assert code == 2
    for w in words:
        assert w in err


def test_a_failed_write_loses_nothing(tmp_path, capsys, monkeypatch):
    """The directory vanishes while computing: exit 3 and the result on stdout."""
    import harness.files as files
    real = files.atomic_write

    def broken(path, write):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(files, "atomic_write", broken)
    code, out, err = run(st_main, ["threshold", *FAST, "--no-check", "--out",
                                   str(tmp_path / "t.json")], capsys)
    assert code == 3 and "could not be written" in err and "No space left" in err
    assert json.loads(out)["m"] == 7 and "eigenmode" in json.loads(out)
    monkeypatch.setattr(files, "atomic_write", real)


def test_files_honour_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        out = tmp_path / "s.csv"
        scan(Problem(nu=0.47, x0=0.32, A=33.5), {"tau": [0.0]}, out=out, progress=False,
             modes=range(6, 9), N=24, N_base=64, check=False)
        assert (out.stat().st_mode & 0o777) == 0o644
        assert bs_main(["--d-over-h", "4", "--out", str(tmp_path / "p.csv")]) == 0
        assert (tmp_path / "p.csv").stat().st_mode & 0o777 == 0o644
    finally:
        os.umask(old)


# ---------------------------------------------------------- resume, fit ----

def _scan_file(tmp_path, name="s.csv", taus="0,0.5"):
    path = tmp_path / name
    assert st_main(["scan", "--tau", taus, "--a-over-lg", "33.5", *FAST, "--no-check",
                    "--no-progress", "--out", str(path)]) == 0
    return path


@pytest.mark.parametrize("name", ["s.csv", "s.h5"])
def test_resume_refuses_the_same_grid_in_another_order(tmp_path, capsys, name):
    path = _scan_file(tmp_path, name)
    before = path.read_bytes()
    capsys.readouterr()
    code, _, err = run(st_main, ["scan", "--tau", "0.5,0", "--a-over-lg", "33.5", *FAST,
                                 "--no-check", "--no-progress", "--out", str(path),
                                 "--resume"], capsys)
    assert code == 2 and "tau values" in err and "order" in err
    assert path.read_bytes() == before
    code, _, err = run(st_main, ["scan", "--tau", "0,0.5", "--a-over-lg", "33.5", *FAST,
                                 "--no-check", "--no-progress", "--out", str(path),
                                 "--resume", "--modes", "6:9"], capsys)
    assert code == 2 and "its modes is 6..8, this scan's is 6..9" in err
    code, _, err = run(st_main, ["scan", "--tau", "0,0.5", "--a-over-lg", "33.5", *FAST,
                                 "--no-check", "--no-progress", "--out", str(path),
                                 "--resume", "--x0", "0.25"], capsys)
    assert code == 2 and "its fixed is {'x0': " in err and "'x0': 0.25}" in err, err


@pytest.mark.parametrize("name, content", [
    ("junk.csv", b"tau,m\n0,7\n"),
    ("junk.h5", b"\x89HDF\r\n\x1a\n" + b"\x00" * 64),
    ("junk2.h5", bytes(range(256)) * 4),
])
def test_resume_on_a_file_that_is_not_a_scan(tmp_path, capsys, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    code, _, err = run(st_main, ["scan", "--tau", "0,0.5", *FAST, "--out", str(path),
                                 "--resume", "--no-progress"], capsys)
    assert code == 2 and str(path) in err and "not" in err
    assert "Traceback" not in err and path.read_bytes() == content


def test_failed_points_exit_non_zero_and_can_be_retried(tmp_path, capsys):
    """Every point lifts off before wrinkling: exit 1 with the count; --resume
    --retry-failed computes them again (and only them)."""
    path = tmp_path / "f.csv"
    args = ["scan", "--a-over-lg", "4,5", *FAST, "--no-check", "--no-progress", "--out",
            str(path)]
    code, _, err = run(st_main, args, capsys)
    assert code == 1 and "2 failed" in err and "--retry-failed" in err
    code, _, err = run(st_main, [*args, "--resume"], capsys)           # nothing recomputed
    assert code == 1 and len(ScanTable.read(path)) == 2
    code, _, err = run(st_main, [*args, "--resume", "--retry-failed"], capsys)
    assert code == 1 and "2 failed" in err


def test_fit_refuses_a_damaged_table_by_line(tmp_path, capsys):
    path = _scan_file(tmp_path, taus="0,0.25,0.5,0.75")
    lines = path.read_text().splitlines(keepends=True)
    header = next(i for i, x in enumerate(lines) if not x.startswith("#"))
    # a truncated last row: refused (resume reads it up to the last complete row)
    cut = tmp_path / "cut.csv"
    cut.write_text("".join(lines)[:-20])
    code, _, err = run(st_main, ["fit", str(cut)], capsys)
    assert code == 2 and str(cut) in err and f"line {len(lines)}" in err
    assert len(ScanTable.read(cut)) == 3
    # an inf and a negative threshold: refused by line
    for bad, word in (("inf", "inf"), ("-16.0", "-16")):
        row = lines[header + 2].split(",")
        row[5] = bad                                  # d_w_over_h
        broken = tmp_path / f"b{word}.csv"
        broken.write_text("".join(lines[:header + 2] + [",".join(row)] + lines[header + 3:]))
        code, _, err = run(st_main, ["fit", str(broken)], capsys)
        assert code == 2 and f"line {header + 3}" in err and "d_w_over_h" in err
        assert word in err


def test_fit_refuses_a_duplicated_row_and_a_repeated_filter(tmp_path, capsys):
    path = _scan_file(tmp_path, taus="0,0.25,0.5,0.75")
    lines = path.read_text().splitlines(keepends=True)
    header = next(i for i, x in enumerate(lines) if not x.startswith("#"))
    twice = tmp_path / "twice.csv"
    twice.write_text("".join(lines + [lines[header + 2]]))
    code, _, err = run(st_main, ["fit", str(twice)], capsys)
    assert code == 2 and f"line {header + 3} and line {len(lines) + 1}" in err, err
    assert "same point" in err and "tau = 0.25" in err
    code, _, err = run(st_main, ["fit", str(path), "--where", "A=33.5", "--where", "A=100"],
                       capsys)
    assert code == 2 and "--where A given twice" in err, err


def test_two_series_fit_is_refused_with_a_hint_that_works(tmp_path, capsys):
    path = tmp_path / "two.csv"
    assert st_main(["scan", "--a-over-lg", "33.5,50", "--tau", "0,0.25,0.5", *FAST,
                    "--modes", "5:10", "--no-check", "--no-progress", "--out", str(path)]) == 0
    capsys.readouterr()
    code, _, err = run(st_main, ["fit", str(path)], capsys)
    assert code == 2 and "2 rows at tau = 0" in err and "--where A=VALUE" in err
    code, out, _ = run(st_main, ["fit", str(path), "--where", "A=33.5", "--json"], capsys)
    assert code == 0 and json.loads(out)["n"] == 3


# ------------------------------------------------------------ exit codes ----

def test_unconverged_base_state_exits_1(capsys):
    code, out, err = run(bs_main, ["--d-over-h", "16", "--N", "24", "--json"], capsys)
    assert code == 1 and json.loads(out)["converged"] is False
    assert "not resolved" in err and "raise --N" in err


def test_interrupt_exits_130(capsys, monkeypatch):
    import basestates.cli as cli

    def interrupted(*a, **k):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli, "solve", interrupted)
    code, _, err = run(bs_main, ["--d-over-h", "4"], capsys)
    assert code == 130 and "interrupted" in err


def test_settings_object_names_the_field_in_the_cli_too(capsys):
    """The CLI and the API refuse with the same message (one validation)."""
    code, _, err = run(st_main, ["threshold", "--N-base", "11"], capsys)
    with pytest.raises(ValueError) as api:
        Settings(N_base=11)
    assert code == 2 and str(api.value) in err


def test_edge_of_the_modes_exits_1_and_says_widen(capsys):
    code, out, err = run(st_main, ["threshold", "--modes", "6:9", "--tau", "1.5", "--json"],
                         capsys)
    assert code == 1 and "widen --modes" in err and json.loads(out)["edge"] is True


@pytest.mark.parametrize("method", ["newton", "sweep"])
def test_lift_off_before_wrinkling_is_said_the_same_way(method, capsys):
    code, _, err = run(st_main, ["threshold", "--a-over-lg", "4", "--method", method], capsys)
    assert code == 1 and "lift-off" in err and "a/l_g = 4" in err and "Type II" in err


def test_a_mode_stable_up_to_the_bound_does_not_abort_newton():
    """d_w(8) = 17.01 > delta_max = 17: mode 8 is stable there, m* = 7 is not."""
    a = find_threshold(Problem(nu=0.47, x0=0.3), delta_max=17.0, check=False)
    b = find_threshold(Problem(nu=0.47, x0=0.3), delta_max=17.0, check=False, method="sweep")
    assert a.m == b.m == 7 and abs(a.d_w_over_h / b.d_w_over_h - 1) < 1e-9


@pytest.mark.parametrize("kw, words", [
    (dict(N=200), ["N = 200", "3N/2 = 300", "--no-check"]),
    (dict(N_base=700), ["N_base = 700", "3 N_base/2"]),
    (dict(N_base_max=5000), ["N_base_max = 5000", "at most 1024"]),
])
def test_settings_that_would_fail_later_are_refused_now(kw, words):
    with pytest.raises(ValueError) as err:
        Settings(**kw)
    for w in words:
        assert w in str(err.value)
    assert Settings(N=200, check=False).N == 200
    assert Settings(N_base=300).N_base_max == 300       # the default limit follows N_base


def test_basestate_newton_failure_exits_1(capsys, monkeypatch):
    import basestates.cli as cli
    from basestates import NewtonError

    def fails(*a, **k):
        raise NewtonError("Newton did not converge (mocked)")
    monkeypatch.setattr(cli, "solve", fails)
    code, _, err = run(bs_main, ["--d-over-h", "4"], capsys)
    assert code == 1 and "did not converge" in err


@pytest.mark.parametrize("main, argv, words", [
    (bs_main, ["--d-over-h", "16", "--a-over-lg", "5"], ["whole sheet lifts off"]),
    (st_main, ["threshold", "--tau", "3", "--d-max", "40", "--modes", "5:9"],
     ["goes unstable below d/h = 40"]),
])
def test_a_computation_without_result_exits_1_not_2(main, argv, words, capsys):
    """The input was accepted and computed on: exit 1 with the reason (exit 2
    is only for a refusal before computing)."""
    code, _, err = run(main, argv, capsys)
    assert code == 1
    for w in words:
        assert w in err


@pytest.mark.parametrize("command", ["stability", "postbuckling"])
def test_validate_checks_its_destinations_before_computing(command, tmp_path, capsys):
    """validate --write into a file without the markers, or --figure over an
    existing file, is refused at once (it used to compute for a minute first,
    then fail, or replace the figure)."""
    from postbuckling.cli import main as pb_main
    entry = st_main if command == "stability" else pb_main
    plain = tmp_path / "plain.md"
    plain.write_text("no markers here\n")
    code, out, err = run(entry, ["validate", "--write", str(plain)], capsys)
    assert code == 2 and "has no <!--" in err and "marker" in err and out == ""
    code, _, err = run(entry, ["validate", "--write", str(tmp_path / "missing.md")], capsys)
    assert code == 2 and "no such file" in err
    if command == "stability":
        fig = tmp_path / "c.png"
        fig.write_bytes(b"precious")
        code, _, err = run(entry, ["validate", "--figure", str(fig)], capsys)
        assert code == 2 and "--overwrite" in err and fig.read_bytes() == b"precious"


@pytest.mark.parametrize("dpi", ["0", "100000"])
def test_map_dpi_is_refused_before_the_map_is_computed(dpi, tmp_path, capsys):
    code, _, err = run(st_main, ["map", "--d-range", "12:20:3", *FAST, "--dpi", dpi,
                                 "--out", str(tmp_path / "m.png")], capsys)
    assert code == 2 and f"--dpi {dpi}" in err and "[10, 1200]" in err
    assert not (tmp_path / "m.png").exists()


def test_a_scan_whose_file_vanishes_keeps_every_row(tmp_path, capsys, monkeypatch):
    """The output directory is removed while the scan runs: it computes on,
    prints every row on stdout and exits 3 (it used to end in a traceback and
    lose the rows)."""
    import shutil
    import stability.scans.drivers as drivers
    where = tmp_path / "out"
    where.mkdir()
    real = drivers._Sink.add

    def add_then_vanish(self, row):
        real(self, row)
        shutil.rmtree(where, ignore_errors=True)
    monkeypatch.setattr(drivers._Sink, "add", add_then_vanish)
    code, out, err = run(st_main, ["scan", "--tau", "0,0.5", *FAST, "--no-check",
                                   "--no-progress", "--out", str(where / "s.csv")], capsys)
    assert code == 3 and "does not hold the scan" in err
    lines = [line for line in out.splitlines() if not line.startswith("#")]
    assert lines[0].startswith("tau,") and len(lines) == 3     # header and both rows


def test_a_scan_file_that_cannot_be_created_is_refused_before_computing(capsys):
    code, _, err = run(st_main, ["scan", "--tau", "0,0.5", *FAST, "--no-check",
                                 "--no-progress", "--out", "/proc/x.csv"], capsys)
    assert code == 2 and "/proc/x.csv" in err and "nothing was computed" in err


@pytest.mark.parametrize("call, exc, words", [
    (lambda: bs.solve(Problem(), "8"), ValueError, ["delta = '8'", "must be a number"]),
    (lambda: bs.solve(Problem(), True), ValueError, ["delta = True"]),
    (lambda: bs.solve(Problem(gravity=0.0), 8.0), ValueError,
     ["gravity = 0", "solve_fixed_radius"]),
    (lambda: _pb_follow("15:17:5"), ValueError, ["d_range = '15:17:5'", "numpy.linspace"]),
    (lambda: _pb_follow([15.0], settings={"n_in": 40}), TypeError,
     ["settings = {'n_in': 40}", "postbuckling.Settings"]),
    (lambda: _pb_follow([15.0], resume="b.h5"), TypeError, ["resume = 'b.h5'", "store.read"]),
])
def test_the_api_names_its_parameters(call, exc, words):
    with pytest.raises(exc) as err:
        call()
    for w in words:
        assert w in str(err.value)


def _pb_follow(d_range, **kw):
    from postbuckling import follow
    return follow(Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0), 7, d_range, **kw)


def test_a_scan_with_m_star_at_an_edge_says_so(capsys):
    """m* = 8 at the lower end of --modes 8:10: 'widen --modes', not a
    resolution failure."""
    code, _, err = run(st_main, ["scan", "--tau", "0,0.5", "--a-over-lg", "33.5", "--modes",
                                 "8:10", "--N", "24", "--N-base", "64", "--no-progress"],
                       capsys)
    assert code == 1 and "2 have m* at an end of the searched modes (widen --modes)" in err, err
    assert "resolution check" not in err


def test_a_far_guess_is_dropped_for_a_cold_start():
    p = Problem(nu=0.47, x0=0.32, A=33.5)
    far = find_threshold(p, guess=(1e6, 7), check=False)
    cold = find_threshold(p, check=False)
    assert not far.continued and far.m == cold.m
    assert far.d_w_over_h == pytest.approx(cold.d_w_over_h, rel=1e-9)


def test_a_resolution_check_failed_by_rounding_says_lower_n(capsys):
    """N = 170 (3N/2 = 255): the drift is rounding (1e-4 to 5e-4 depending on
    the BLAS build, against 1e-8 at N = 96), so the remedy is a lower N, not a
    higher one; exit 1."""
    code, _, err = run(st_main, ["threshold", "--N", "170"], capsys)
    assert code == 1 and "lower --N" in err and "raise --N and" not in err, err
    drift = float(re.search(r"drift ratio ([0-9.e+-]+),", err).group(1))
    assert 1e-5 < drift < 1e-2 and "tolerance 1e-05" in err, err
    code, _, err = run(st_main, ["threshold", "--N", "171"], capsys)   # was an OverflowError
    assert code == 1 and "lower --N" in err and "Traceback" not in err, err
