"""The command lines of basestates and stability."""
import argparse
import json
import math
import subprocess
import sys

import pytest


from basestates import paper
from basestates.cli import main as bs_main
from stability.cli import main as st_main


def run(mod, *args):
    """The command in a subprocess that imports this checkout (whatever the cwd)."""
    from scan_helpers import ROOT, env
    return subprocess.run([sys.executable, "-m", mod, *args], capture_output=True, text=True,
                          timeout=600, cwd=ROOT, env=env())


def test_basestate_json(capsys):
    assert bs_main(["--d-over-h", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("R_over_lg", "F_tilde", "N", "converged"):
        assert key in out
    assert out["converged"] is True and out["N"] == 96


def test_basestate_si_and_csv(tmp_path, capsys):
    csv = tmp_path / "p.csv"
    assert bs_main(["--material", "mold_star_15", "--h", "0.27e-3", "--a", "0.104", "--mu", "0",
                    "--d", "4.66e-3", "--json", "--out", str(csv)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert math.isclose(out["R_m"], out["R_over_lg"] * out["l_g_m"])
    lines = csv.read_text().splitlines()
    assert lines[1].startswith("x,W,slope") and len(lines) > 300
    assert "nan" not in csv.read_text().lower()


def test_basestate_bad_input_names_parameter():
    r = run("basestates", "--d-over-h", "4", "--nu", "0.7")
    assert r.returncode == 2 and "nu = 0.7" in r.stderr
    r = run("basestates", "--d-over-h", "16", "--a-over-lg", "5")   # computed: lifts off
    assert r.returncode == 1 and "whole sheet lifts off" in r.stderr
    r = run("basestates", "--d", "1e-3")
    assert r.returncode == 2 and "needs a sheet" in r.stderr


def test_threshold_json(capsys):
    st_main(["threshold", "--nu", "0.47", "--x0", "0.3", "--a-over-lg", "inf", "--tau", "0",
             "--modes", "5:9", "--json", "--no-check"])
    out = json.loads(capsys.readouterr().out)
    for key in ("model", "backend", "N", "m", "d_w_over_h", "modes"):
        assert key in out
    assert out["model"] == "coupled" and out["backend"] == "dense"
    assert [row["m"] for row in out["modes"]] == [5, 6, 7, 8, 9]
    assert out["m"] == paper.M0 and abs(out["d_w_over_h"] - paper.D_W0_OVER_H) < 1.0


def test_threshold_si_gives_metres(capsys):
    st_main(["threshold", "--material", "mold_star_15", "--h", "0.27e-3", "--a", "0.104",
             "--mu", "0.32", "--modes", "6:10", "--json", "--no-check"])
    out = json.loads(capsys.readouterr().out)
    assert math.isclose(out["d_w"], out["d_w_over_h"] * 0.27e-3)
    assert 4e-3 < out["d_w"] < 6e-3


def test_threshold_errors():
    r = run("stability", "threshold", "--modes=-1:3")
    assert r.returncode == 2 and "m = -1" in r.stderr
    r = run("stability", "threshold", "--N", "6", "--modes", "5:6")
    assert r.returncode == 2 and "N = 6" in r.stderr


def test_threshold_saves_result(tmp_path, capsys):
    path = tmp_path / "t.json"
    st_main(["threshold", "--modes", "6:8", "--no-check", "--out", str(path)])
    data = json.loads(path.read_text())
    assert data["m"] == 7 and len(data["eigenmode"]["x"]) == len(data["eigenmode"]["f"])
    assert max(abs(v) for v in data["eigenmode"]["f"]) == 1.0
    assert "nan" not in path.read_text().lower()


def map_parser():
    from stability.cli import map as map_cli
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command", required=True)
    map_cli.add_parser(sub)
    return p


def test_map_command_writes_png(tmp_path, capsys):
    from stability.cli import map as map_cli
    out = tmp_path / "map.png"
    args = map_parser().parse_args(["map", "--d-range", "12:20:3", "--modes", "6:8",
                                    "--N", "24", "--N-base", "64", "--out", str(out)])
    assert map_cli.run(args) == 0
    assert out.exists() and out.stat().st_size > 1000
    with open(out, "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    text = capsys.readouterr().out
    assert "stability map written" in text and "m* = 7" in text   # the paper model gives 6


def test_map_command_arguments():
    from stability.cli import map as map_cli
    p = map_parser()
    with pytest.raises(SystemExit):
        p.parse_args(["map", "--d-range", "5:2:4", "--out", "x.png"])
    with pytest.raises(SystemExit):
        p.parse_args(["map", "--d-range", "1:2", "--out", "x.png"])
    args = p.parse_args(["map", "--d-range", "2:4:3", "--out", "x.svg"])
    assert args.d_range == (2.0, 4.0, 3)
    with pytest.raises(ValueError, match="suffix"):
        map_cli.run(args)


def test_json_writes_infinity_as_the_string_inf(capsys):
    """One convention everywhere (harness.jsonable): a/l_g = inf is "inf"."""
    assert bs_main(["--d-over-h", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["A"] == "inf"
    st_main(["threshold", "--modes", "6:8", "--no-check", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert out["A"] == "inf" and out["drift"] is None and out["converged"] is None


def test_unchecked_threshold_prints_not_checked(capsys):
    st_main(["threshold", "--modes", "6:8", "--no-check"])
    text = capsys.readouterr().out
    assert "not checked" in text and "converged: True" not in text


def test_help_shows_the_settings_defaults(capsys):
    from stability import DEFAULTS
    with pytest.raises(SystemExit):
        st_main(["threshold", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"(default {DEFAULTS.N})" in text and f"(default {DEFAULTS.N_base})" in text
    assert "(default 2:14)" in text


@pytest.mark.parametrize("mod, args", [
    ("basestates", ["--d-over-h", "4"]),
    ("stability", ["threshold", "--modes", "6:8"]),
    ("postbuckling", ["axisymmetric", "--d-over-h", "4", "--nu", "0.47", "--x0", "0.32",
                      "--a-over-lg", "33.5", "--tau", "0", "--n-in", "32"]),
])
def test_stdout_that_fails_is_handled_in_every_command_line(mod, args):
    """stdout on a full device (/dev/full: ENOSPC) exits 3 with the reason; a
    pipe closed by its reader (``| head``) ends quietly; never a traceback."""
    from scan_helpers import ROOT, env
    cmd = [sys.executable, "-m", mod, *args]
    with open("/dev/full", "w") as full:
        p = subprocess.run(cmd, stdout=full, stderr=subprocess.PIPE, text=True, timeout=600,
                           cwd=ROOT, env=env())
    assert p.returncode == 3 and "could not be written" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr
    q = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT,
                         env=env())
    q.stdout.close()                                 # the reader goes away at once
    err = q.stderr.read().decode()
    q.wait(timeout=600)
    assert q.returncode in (0, 1), err            # 1: this coarse state is not resolved
    assert "Traceback" not in err and "BrokenPipe" not in err, err


@pytest.mark.parametrize("mod, args, out", [
    ("stability", ["scan", "--tau", "0:1:60", "--a-over-lg", "33.5", "--modes", "6:8",
                   "--N", "24", "--N-base", "64", "--no-progress"], "s.csv"),
    ("postbuckling", ["follow", "--m", "7", "--d-range", "12:30:40", "--nu", "0.47", "--x0",
                      "0.32", "--a-over-lg", "33.5", "--tau", "0", "--n-in", "40",
                      "--no-progress"], "b.h5"),
])
def test_sigint_while_computing_exits_130_and_keeps_the_file(mod, args, out, tmp_path):
    """Ctrl-C in the middle of a scan or a branch: exit 130, 'interrupted' on
    stderr, the file readable (the latency is measured in benchmarks, not here)."""
    import signal
    import time
    from scan_helpers import ROOT, env
    path = tmp_path / out
    # a shell without job control starts background jobs with SIGINT ignored
    # (and Python then installs no KeyboardInterrupt): the child gets the default
    q = subprocess.Popen([sys.executable, "-m", mod, *args, "--out", str(path)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=env(),
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not path.exists() and time.monotonic() < deadline and q.poll() is None:
        time.sleep(0.1)
    time.sleep(1.0)                                  # in the middle of a point
    assert q.poll() is None, q.stderr.read().decode()
    q.send_signal(signal.SIGINT)
    _, err = q.communicate(timeout=60)
    assert q.returncode == 130 and b"interrupted" in err and b"Traceback" not in err, err
    if out.endswith(".csv"):
        from stability.scans import ScanTable
        assert ScanTable.read(path) is not None
    else:
        from postbuckling import store
        assert store.read(path) is not None
