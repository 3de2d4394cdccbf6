"""python -m postbuckling: bad input refused by name, exit codes, JSON, files.

Exit codes are the toolkit's: 0 done, 1 computed but not converged, 2 refused
before computing, 3 the file could not be written, 130 interrupted.
"""
import json

import pytest

from postbuckling import store
from postbuckling.cli import main

from cli_helpers import run as run_main

FIG2 = ["--nu", "0.47", "--x0", "0.32", "--a-over-lg", "33.5", "--tau", "0"]
#: coarse for speed, with the tolerances loosened to what it reaches (see
#: tests/test_postbuckling_continuation.py: the indicators at n_in = 40)
COARSE = ["--n-in", "40", "--n-theta", "4", "--energy-tol", "1e-2", "--tail-tol", "0.1",
          "--fixed-grid"]


def run(argv, capsys):
    return run_main(main, argv, capsys)


@pytest.mark.parametrize("argv, words", [
    (["follow", "--m", "7", "--d-range", "1:20:5", *FIG2[:-1], "0.5"],
     ["d/h = 1 is below the slip onset", "partly stuck", "--slip complete"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", "--a-over-lg", "inf", "--tau", "0"],
     ["a/l_g = inf", "finite sheet", "--a-over-lg"]),
    (["follow", "--m", "1", "--d-range", "12:20:5", *FIG2], ["m = 1", "integer >= 2"]),
    (["follow", "--m", "7", "--d-range", "20,12", *FIG2], ["d_range", "increase"]),
    (["follow", "--m", "7", "--d-range", "-2:12:4", *FIG2], ["d/h", "> 0"]),
    (["follow", "--m", "7", "--d-range", "12:x:4", *FIG2], ["--d-range"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--n-in", "8"],
     ["n_in = 8", "[16, 160]"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--n-theta", "0"],
     ["n_theta = 0"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", "--nu", "0.7", "--a-over-lg", "33.5"],
     ["nu = 0.7", "(-1, 0.5]"]),
    (["follow", "--m", "7", "--d-range", "2:20:5", "--material", "mold_star_15", "--h",
      "2.7e-4", "--a", "0.104"], ["d/h = 2 is below the slip onset d*/h"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--out", "b.csv"],
     ["--out", "*.h5"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--resume"],
     ["--resume needs --out"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--resume", "--out", "none.h5"],
     ["does not exist"]),
    (["axisymmetric", "--d-over-h", "-1", *FIG2], ["--d-over-h", "> 0"]),
    (["axisymmetric", "--d-over-h", "inf", *FIG2], ["--d-over-h", "finite"]),
    (["axisymmetric", "--d-over-h", "8", *FIG2, "--mu", "0.5"], ["--mu 0.5", "--tau"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--mu", "0.5"], ["--mu 0.5"]),
    (["axisymmetric", "--d-over-h", "8", "--x0", "40", "--a-over-lg", "33.5"],
     ["wider than the sheet"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--n-theta", "1"],
     ["n_theta = 1", "n_theta >= 2", "postbuckling axisymmetric"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--resume", "--overwrite",
      "--out", "b.h5"], ["--resume continues FILE, --overwrite replaces it"]),
    (["axisymmetric", "--d-over-h", "8", *FIG2, "--n-theta", "4"],
     ["unrecognized arguments: --n-theta"]),
    (["axisymmetric", "--d-over-h", "8", *FIG2, "--dealias"],
     ["unrecognized arguments: --dealias"]),
    (["axisymmetric", "--d-over-h", "8", *FIG2, "--collocate"],
     ["unrecognized arguments: --collocate"]),
    (["axisymmetric", "--d-over-h", "8", *FIG2, "--fixed-grid"],
     ["unrecognized arguments: --fixed-grid"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--dealias", "--collocate"],
     ["--collocate", "not allowed with argument --dealias"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--fixed-grid", "--n-theta-max",
      "10"], ["--fixed-grid keeps the grid", "--n-theta-max", "one or the other"]),
    (["stability", "--m", "7", "--d-over-h", "17", *FIG2, "--fixed-grid", "--n-in-max", "80"],
     ["--fixed-grid keeps the grid", "--n-in-max"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--n-theta", "8", "--n-theta-max",
      "6"], ["n_theta_max = 6 is below n_theta = 8"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--eigenvalues", "8"],
     ["--eigenvalues applies to the Bloch stability", "add --stability"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--backend", "slepc"],
     ["--backend applies to the Bloch stability"]),
    (["follow", "--m", "7", "--d-range", "12:20:5", *FIG2, "--stability", "--eigenvalues",
      "0"], ["--eigenvalues 0", "between 1 and 50"]),
    (["stability", "--m", "7", "--d-over-h", "17", *FIG2, "--eigenvalues", "51"],
     ["--eigenvalues 51", "between 1 and 50"]),
    (["stability", "--m", "7", "--d-over-h", "17", *FIG2, "--backend", "dense"],
     ["--backend", "invalid choice"]),
    (["stability", "--m", "7", "--d-over-h", "-3", *FIG2], ["--d-over-h -3", "> 0"]),
    (["stability", "--m", "1", "--d-over-h", "17", *FIG2], ["m = 1", "integer >= 2"]),
    (["stability", "--m", "7", "--d-over-h", "17", *FIG2, "--stability"],
     ["unrecognized arguments: --stability"]),
])
def test_bad_input_is_refused_by_name(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(argv, capsys)
    assert code == 2, err
    for w in words:
        assert w in err, (w, err)
    assert not list(tmp_path.iterdir())                 # nothing written


def test_existing_file_is_not_overwritten(capsys, tmp_path):
    target = tmp_path / "b.h5"
    target.write_text("keep me")
    code, _, err = run(["follow", "--m", "7", "--d-range", "8:9:2", *FIG2, *COARSE,
                        "--out", str(target)], capsys)
    assert code == 2 and "--overwrite" in err and target.read_text() == "keep me"


def test_resume_of_a_foreign_file_is_refused(capsys, tmp_path):
    target = tmp_path / "b.h5"
    target.write_text("not hdf5")
    code, _, err = run(["follow", "--m", "7", "--d-range", "8:9:2", *FIG2, *COARSE,
                        "--out", str(target), "--resume"], capsys)
    assert code == 2 and "is not an HDF5 file" in err and "a postbuckling branch file" in err


def test_axisymmetric_json(capsys):
    code, out, _ = run(["axisymmetric", "--d-over-h", "8", *FIG2, "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["R_over_lg"] == pytest.approx(7.93875, rel=1e-5)      # basestates: 7.938750
    assert d["F_tilde"] == pytest.approx(161.6426, rel=1e-5)       # basestates: 161.64262


def test_axisymmetric_lift_off_does_not_converge(capsys):
    """A small sheet lifted high: the detachment line reaches the edge."""
    code, _, err = run(["axisymmetric", "--d-over-h", "60", "--nu", "0.47", "--x0", "0.32",
                        "--a-over-lg", "8", "--tau", "0", "--n-in", "32"], capsys)
    assert code == 1 and "edge" in err


def test_follow_json_file_and_resume(capsys, tmp_path):
    target = tmp_path / "b.h5"
    argv = ["follow", "--m", "7", "--d-range", "15,16,16.5", *FIG2, *COARSE, "--json",
            "--no-progress", "--out", str(target)]
    code, out, _ = run(argv, capsys)
    assert code == 0
    d = json.loads(out)
    assert d["m"] == 7 and 15 < d["d_w_over_h"] < 16 and d["supercritical"] is True
    assert [s["d_over_h"] for s in d["steps"]] == [15, 16, 16.5]
    for s in d["steps"]:
        assert set(s) >= {"d_over_h", "F_tilde", "amplitude_over_h", "converged"}
    stored = store.read(target)
    assert stored.complete and [s.F_tilde for s in stored.steps] == \
        [s["F_tilde"] for s in d["steps"]]
    code, out2, _ = run(argv + ["--resume"], capsys)
    assert code == 0 and json.loads(out2)["steps"] == d["steps"]
    code, _, err = run(argv, capsys)                       # exists, no --overwrite
    assert code == 2 and "--overwrite" in err


def test_follow_that_cannot_finish_exits_1(capsys):
    """A small sheet: the detachment line reaches the edge before the last lift."""
    code, _, err = run(["follow", "--m", "7", "--d-range", "10:60:3", "--nu", "0.47",
                        "--x0", "0.32", "--a-over-lg", "10", "--tau", "0", *COARSE,
                        "--no-progress"], capsys)
    assert code == 1 and "edge" in err


def test_interrupt_keeps_the_steps_and_exits_130(capsys, tmp_path, monkeypatch):
    import postbuckling.cli as cli
    real = cli.follow

    def interrupted(*a, on_step=None, **k):
        def stop(partial):
            on_step(partial)
            if len(partial.steps) == 2:
                raise KeyboardInterrupt
        return real(*a, on_step=stop, **k)

    monkeypatch.setattr(cli, "follow", interrupted)
    target = tmp_path / "b.h5"
    code, _, err = run(["follow", "--m", "7", "--d-range", "15,16,16.5", *FIG2, *COARSE,
                        "--no-progress", "--out", str(target)], capsys)
    assert code == 130 and "--resume" in err
    assert [s.d_over_h for s in store.read(target).steps] == [15, 16]
    monkeypatch.setattr(cli, "follow", real)
    code, out, _ = run(["follow", "--m", "7", "--d-range", "15,16,16.5", *FIG2, *COARSE,
                        "--no-progress", "--out", str(target), "--resume", "--json"], capsys)
    assert code == 0
    resumed = json.loads(out)["steps"]
    code, out, _ = run(["follow", "--m", "7", "--d-range", "15,16,16.5", *FIG2, *COARSE,
                        "--no-progress", "--json"], capsys)
    whole = json.loads(out)["steps"]
    assert [s["d_over_h"] for s in resumed] == [15, 16, 16.5]
    for a, b in zip(resumed, whole):
        assert a["F_tilde"] == pytest.approx(b["F_tilde"], rel=1e-9)


def test_unwritable_result_is_printed_and_exits_3(capsys, tmp_path, monkeypatch):
    import harness.files as files

    def refuse(path, write):
        raise OSError("disk full")

    monkeypatch.setattr(files, "atomic_write", refuse)
    import harness.store as hdf5
    monkeypatch.setattr(hdf5, "atomic_write", refuse)
    code, out, err = run(["follow", "--m", "7", "--d-range", "8,9", *FIG2, *COARSE,
                          "--no-progress", "--json", "--out", str(tmp_path / "b.h5")], capsys)
    assert code == 3 and "disk full" in err
    assert [s["d_over_h"] for s in json.loads(out)["steps"]] == [8, 9]


def test_an_unresolved_branch_exits_1_naming_the_indicator_and_the_remedy(capsys):
    """The coarse branch at the default tolerances: computed, every step
    reported with its indicators, exit 1 with what failed and what to raise."""
    code, out, err = run(["follow", "--m", "7", "--d-range", "15,16.5", *FIG2, "--n-in", "40",
                          "--n-theta", "4", "--fixed-grid", "--no-progress", "--json"], capsys)
    assert code == 1
    steps = json.loads(out)["steps"]
    assert [s["converged"] for s in steps] == [False, False]
    assert all(s["energy_gap"] > 1e-4 for s in steps)
    assert "d/h = 16.5 is not resolved" in err and "energy_gap" in err
    assert "angular_tail" in err and "raise --n-theta" in err


def test_a_diverged_newton_is_not_called_lift_off(capsys):
    """The state exists (R = 12.17 l_g < a = 33.5 l_g at d/h = 16): an
    unresolved discretisation that does not converge says so, and never that
    the sheet lifts off (which only a converged state beyond the edge is)."""
    code, _, err = run(["axisymmetric", "--d-over-h", "16", *FIG2, "--n-in", "20",
                        "--n-out", "8"], capsys)
    assert code == 1 and "did not converge" in err and "lifts off" not in err


def test_follow_that_does_not_converge_returns_the_steps_done(capsys):
    """n_in = n_out = 16: the axisymmetric scan fails above d/h ~ 9.7; follow
    returns the partial branch (exit 1, the reason, the lift reached)
    instead of raising."""
    from basestates import Problem
    from postbuckling import Settings, follow
    b = follow(Problem(nu=0.47, x0=0.32, A=33.5, tau=0.0), 7, [8.0, 12.0, 16.0],
               Settings(n_in=16, n_out=16, n_theta=4))
    assert not b.complete and "did not converge" in b.message and "raise --n-in" in b.message
    assert [s.d_over_h for s in b.steps] == [8.0] and b.d_w_over_h is None


def test_the_output_states_the_tolerances_of_converged(capsys):
    code, out, _ = run(["follow", "--m", "7", "--d-range", "15", *FIG2, *COARSE,
                        "--no-progress", "--json"], capsys)
    assert code == 0
    tol = json.loads(out)["tolerances"]
    assert tol == {"energy_gap": 1e-2, "radial_tail": 0.1, "angular_tail": 0.1}
    code, out, _ = run(["axisymmetric", "--d-over-h", "8", *FIG2, "--json"], capsys)
    assert json.loads(out)["tolerances"] == {"energy_gap": 1e-4, "radial_tail": 1e-4}


def test_check_resolution_reports_and_exits_1_when_it_misses(capsys):
    """At the coarse grid (n_in = 40, n_theta = 4) the last state changes by
    more than the check's tolerances on the finer grid: exit 1 naming the
    measure; the JSON holds the check with its tolerances."""
    argv = ["follow", "--m", "7", "--d-range", "15,16.5", *FIG2, *COARSE, "--json",
            "--no-progress", "--check-resolution"]
    code, out, err = run(argv, capsys)
    c = json.loads(out)["resolution_check"]
    assert (c["n_in"], c["n_theta"], c["d_over_h"]) == (60, 8, 16.5) and c["solved"]
    assert c["tolerances"] == {"force_change": 1e-4, "amplitude_change": 1e-3,
                               "R_max_change": 1e-4}
    missed = [k for k, tol in c["tolerances"].items() if c[k] > tol]
    assert missed and code == 1
    for k in missed:
        assert f"resolution check at d/h = 16.5 failed: {k}" in err


def test_stability_of_one_state_json(capsys):
    """The 7-fold state just past onset (coarse grid): stable in every block,
    the rotation found in block 0; exit 0 (the coarse tolerances are met)."""
    code, out, err = run(["stability", "--m", "7", "--d-over-h", "15.6", *FIG2, *COARSE,
                          "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["wrinkled"] and d["stable"] and d["converged"]
    assert len(d["bloch_min"]) == 4 and min(d["bloch_min"]) > 0
    assert d["bloch_harmonic"] == [7, 6, 5, 4]
    assert abs(d["rotation"]) < 1e-5 and d["blocks"][0]["j"] == 0
    assert d["state"]["d_over_h"] == 15.6


def test_stability_with_friction_gives_every_block_and_the_verdict(capsys):
    """tau = 1 (m* = 8, d_w/h = 18.74; d_w(6), d_w(10) = 19.72, 19.48): the
    8-fold state at 18.9 is stable in every block, j = 1 (harmonics 7, 9 and
    1, with the point force of harmonic 1) included; a subset of the blocks
    gives no whole-disk verdict."""
    code, out, err = run(["stability", "--m", "8", "--d-over-h", "18.9", *FIG2[:-1], "1",
                          "--slip", "complete", *COARSE, "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["blocks_computed"] == [0, 1, 2, 3, 4] and d["stable"] is True
    assert d["bloch_harmonic"] == [8, 7, 6, 5, 4] and min(d["bloch_min"]) > 0
    code, out, err = run(["stability", "--m", "8", "--d-over-h", "18.9", *FIG2[:-1], "1",
                          "--slip", "complete", "--blocks", "1,3", *COARSE, "--json"], capsys)
    assert code == 0, err
    part = json.loads(out)
    assert part["blocks_computed"] == [1, 3] and part["stable"] is None
    assert part["bloch_min"] == pytest.approx([d["bloch_min"][1], d["bloch_min"][3]], rel=1e-9)


def test_stability_below_a_threshold_of_another_harmonic_says_unstable(capsys):
    """The axisymmetric state of the 8-fold run past d_w(7): block 1 (harmonic
    7) is negative, the text says unstable and names the block."""
    code, out, err = run(["stability", "--m", "8", "--d-over-h", "15.5", *FIG2, *COARSE],
                         capsys)
    assert code == 0, err
    assert "axisymmetric state" in out and "is unstable" in out
    row = [line.split() for line in out.splitlines() if line.strip().startswith("1 ")][0]
    assert float(row[1]) < 0 and row[2] == "7" and row[3] == "no"


def test_follow_with_stability_reports_each_step_and_stores_it(capsys, tmp_path):
    target = tmp_path / "b.h5"
    code, out, err = run(["follow", "--m", "8", "--d-range", "15.5,15.9,16.7", *FIG2,
                          *COARSE, "--stability", "--eigenvalues", "4", "--json",
                          "--no-progress", "--out", str(target)], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["bloch"] == {"eigenvalues": 4, "backend": "scipy"}
    for s in d["steps"]:
        assert len(s["bloch_min"]) == 5 and isinstance(s["bloch_stable"], bool)
        assert "stable" in s                         # the sector parity stays
    assert d["steps"][0]["bloch_min"][1] < 0         # harmonic 7 past d_w(7)
    assert d["steps"][-1]["bloch_stable"]
    regained = [e for e in d["secondary"] if e["bloch"] == 1]
    assert regained and regained[0]["kind"] == "regains" and regained[0]["harmonic"] == 7
    assert regained[0]["bracket"] == [15.9, 16.7] and regained[0]["located"]
    assert 15.9 < regained[0]["d_over_h"] < 16.7
    stored = store.read(target)
    assert stored.bloch is not None
    code, out2, err = run(["follow", "--m", "8", "--d-range", "15.5,15.9,16.7", *FIG2, *COARSE,
                           "--json", "--no-progress", "--out", str(target), "--resume"], capsys)
    assert code == 0, err                       # resumed without --stability: the record kept
    assert json.loads(out2)["secondary"] == d["secondary"]
    assert store.read(target).bloch is not None
    assert [b.lowest for b in stored.bloch.steps[0].blocks] == d["steps"][0]["bloch_min"]


def test_stability_of_an_unresolved_state_exits_1_naming_the_indicator(capsys):
    """The coarse grid at the default tolerances: the verdicts are printed,
    the state's missed indicator named with its remedy, exit 1."""
    code, out, err = run(["stability", "--m", "7", "--d-over-h", "15.6", *FIG2, "--n-in", "40",
                          "--n-theta", "4", "--fixed-grid"], capsys)
    assert code == 1
    assert "stable against every angular perturbation" in out
    assert "is not resolved" in err and "raise" in err


def test_stability_with_slepc_gives_scipy_s_verdict(capsys, slepc):
    argv = ["stability", "--m", "7", "--d-over-h", "15.6", *FIG2, *COARSE, "--json",
            "--eigenvalues", "4"]
    code, out, err = run(argv, capsys)
    assert code == 0, err
    code2, out2, err2 = run(argv + ["--backend", "slepc"], capsys)
    assert code2 == 0, err2
    a, b = json.loads(out), json.loads(out2)
    assert b["backend"] == "slepc" and a["bloch_harmonic"] == b["bloch_harmonic"]
    assert a["bloch_min"] == pytest.approx(b["bloch_min"], abs=1e-6)


def test_a_branch_that_wrinkles_before_it_slides_everywhere_exits_2(capsys, tmp_path,
                                                                      monkeypatch):
    """Found while computing (the scan locates d_w below d*), refused like bad
    input (harness.options.Refused passes through computing())."""
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["follow", "--m", "8", "--nu", "0.47", "--x0", "0.3", "--a-over-lg",
                        "100", "--tau", "1", "--d-range", "33:34:2", "--n-in", "40", "--n-out",
                        "16", "--n-theta", "4", "--no-progress"], capsys)
    assert code == 2 and "before it slides everywhere" in err and "--slip complete" in err


@pytest.mark.parametrize("command", [["follow", "--d-range", "12:20:5"],
                                     ["stability", "--d-over-h", "17"]])
def test_the_angular_form_and_the_grid_reach_the_settings_of_follow_and_stability(command):
    from postbuckling.cli import _parser, _settings

    def settings(*extra):
        return _settings(_parser().parse_args(command + ["--m", "7", *FIG2, *extra]))
    assert settings().dealias is True and settings("--dealias").dealias is True
    assert settings("--collocate").dealias is False
    assert settings().adapts and settings().n_theta_max is None
    fixed = settings("--n-theta", "8", "--fixed-grid")
    assert not fixed.adapts and (fixed.n_theta_max, fixed.n_in_max) == (8, 64)
    assert settings("--n-theta-max", "12").largest_n_theta == 12


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """A coarse 7-fold branch stored by follow --out, with its step at 15.6."""
    target = tmp_path_factory.mktemp("stored") / "seven.h5"
    code = main(["follow", "--m", "7", "--d-range", "15.6", *FIG2, *COARSE, "--out",
                 str(target), "--no-progress"])
    assert code == 0
    return target


@pytest.mark.parametrize("extra, words", [
    (["--m", "7"], ["--m: with --branch the problem, m and the tolerances come from the stored file",
                    "--n-in, --n-out, --n-theta re-solve the stored step"]),
    (["--nu", "0.47", "--energy-tol", "1e-3"], ["--nu, --energy-tol: with --branch",
                                                 "drop them"]),
    (["--n-in", "40", "--n-out", "24", "--n-theta", "4"],
     ["--n-in, --n-out, --n-theta", "on that grid already (40/24/4)"]),
    (["--n-in", "500"], ["n_in = 500"]),
    (["--n-theta", "1"], ["--n-theta 1", "axisymmetric grid", "n_theta >= 2"]),
    (["--collocate"], ["--dealias / --collocate: with --branch"]),
    (["--fixed-grid"], ["--fixed-grid: with --branch"]),
    (["--material", "mold_star_15"], ["--material: with --branch"]),
    (["--d-over-h", "15.7"], ["--d-over-h 15.7", "no step at that lift", "d/h = 15.6",
                              "give one of them"]),
    (["--blocks", "4"], ["--blocks 4", "j = 4 outside 0 .. floor(m/2) = 3", "m = 7"]),
    (["--blocks", "1,x"], ["--blocks", "Bloch indices j separated by commas"]),
    (["--blocks", "1,1"], ["--blocks", "each block once"]),
    (["--overwrite"], ["--overwrite applies to --out"]),
    (["--out", "v.csv"], ["--out", ".json"]),
    (["--eigenvalues", "0"], ["--eigenvalues 0", "between 1 and 50"]),
])
def test_stability_of_a_stored_state_refuses_bad_input_by_name(stored, extra, words, capsys,
                                                               tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["stability", "--branch", str(stored), "--d-over-h", "15.6"]
    if "--d-over-h" in extra:
        argv = argv[:-2]
    code, out, err = run(argv + extra, capsys)
    assert code == 2, err
    for w in words:
        assert w in err, (w, err)
    assert out == "" and not list(tmp_path.iterdir())


def test_stability_of_a_stored_state_on_another_grid_is_that_of_the_state_followed_there(
        stored, capsys):
    """--n-in / --n-theta with --branch re-solve the stored step at its lift on
    that grid: the state and its blocks are those of a branch followed on
    that grid afresh (the same equations at the same lift), and the changes
    from the stored grid are reported."""
    grid = ["--n-in", "56", "--n-theta", "6"]
    code, out, err = run(["stability", "--m", "7", "--d-over-h", "15.6", *FIG2, *grid,
                          "--energy-tol", "1e-2", "--tail-tol", "0.1", "--fixed-grid",
                          "--json"], capsys)
    assert code == 0, err
    fresh = json.loads(out)
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6", *grid,
                          "--json"], capsys)
    assert code == 0, err
    mine = json.loads(out)
    assert (mine["state"]["n_in"], mine["state"]["n_out"], mine["state"]["n_theta"]) == (56, 24, 6)
    for key in ("F_tilde", "amplitude_over_h", "R_max_over_lg"):
        assert mine["state"][key] == pytest.approx(fresh["state"][key], rel=1e-8), key
    assert mine["bloch_min"] == pytest.approx(fresh["bloch_min"], rel=1e-6, abs=1e-9)
    assert mine["bloch_harmonic"] == fresh["bloch_harmonic"]
    r = mine["regrid"]
    assert r["stored_grid"] == [40, 24, 4] and r["solved"] and (r["n_in"], r["n_theta"]) == (56, 6)
    coarse = json.loads(run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                             "--json"], capsys)[1])
    assert coarse["regrid"] is None
    assert r["force_change"] == pytest.approx(abs(mine["state"]["F_tilde"]
                                                  / coarse["state"]["F_tilde"] - 1), rel=1e-6)
    assert r["force_change"] > 1e-5          # the coarse grid is not the fine one
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6", *grid],
                         capsys)
    assert code == 0 and "re-solved from the stored grid 40/24/4: F~ changed by" in out


def test_an_axisymmetric_stored_step_is_not_re_solved(capsys, tmp_path):
    target = tmp_path / "flat.h5"
    assert main(["follow", "--m", "7", "--d-range", "14", *FIG2, *COARSE, "--out",
                 str(target), "--no-progress"]) == 0
    capsys.readouterr()
    code, out, err = run(["stability", "--branch", str(target), "--d-over-h", "14",
                          "--n-in", "48"], capsys)
    assert code == 2 and out == ""
    for w in ("--n-in: the step at d/h = 14 is axisymmetric", "linear toolkit's harmonics"):
        assert w in err, (w, err)


def test_a_stored_state_that_does_not_converge_on_the_new_grid_exits_1(stored, capsys,
                                                                      monkeypatch):
    from postbuckling import refine
    from postbuckling.newton import NewtonError

    def diverges(*args, **kwargs):
        raise NewtonError("the iterations ran out")
    monkeypatch.setattr(refine, "solve", diverges)
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                          "--n-in", "48"], capsys)
    assert code == 1 and out == ""
    for w in ("d/h = 15.6 did not converge on the grid 48/24/4", "from its state on 40/24/4",
              "nearer the stored one"):
        assert w in err, (w, err)


@pytest.mark.parametrize("argv, words", [
    (["stability", "--branch", "{d}/none.h5", "--d-over-h", "15.6"], ["--branch", "does not exist"]),
    (["stability", "--branch", "{d}/x.json", "--d-over-h", "15.6"], ["--branch", ".h5"]),
    (["stability", "--d-over-h", "15.6", *FIG2], ["--m is required", "unless --branch"]),
])
def test_stability_without_a_state_to_take_is_refused(argv, words, capsys, tmp_path):
    code, out, err = run([a.format(d=tmp_path) for a in argv], capsys)
    assert code == 2, err
    for w in words:
        assert w in err, (w, err)


def test_stability_of_a_stored_state_is_that_of_the_followed_one(stored, capsys, tmp_path):
    """--branch takes the stored step and its grid: the same blocks as following
    the same lifts afresh; --blocks gives a subset with no verdict; --out
    writes what is printed and is not overwritten without --overwrite."""
    code, out, err = run(["stability", "--m", "7", "--d-over-h", "15.6", *FIG2, *COARSE,
                          "--json"], capsys)
    assert code == 0, err
    fresh = json.loads(out)
    target = tmp_path / "v.json"
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                          "--json", "--out", str(target)], capsys)
    assert code == 0, err
    mine = json.loads(out)
    assert json.loads(target.read_text()) == mine
    assert mine["source"] == str(stored) and mine["stable"] is True
    assert mine["blocks_computed"] == [0, 1, 2, 3]
    assert mine["bloch_min"] == pytest.approx(fresh["bloch_min"], rel=1e-6, abs=1e-9)
    assert mine["bloch_harmonic"] == fresh["bloch_harmonic"]
    assert (mine["state"]["n_in"], mine["state"]["n_theta"]) == (40, 4)
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                          "--blocks", "2,1", "--out", str(target)], capsys)
    assert code == 2 and "--overwrite" in err
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                          "--blocks", "2,1"], capsys)
    assert code == 0, err
    assert "blocks j = 2, 1 only (no verdict on the whole disk)" in out
    rows = {int(r.split()[0]): float(r.split()[1]) for r in out.splitlines()[2:4]}
    assert rows == pytest.approx({2: mine["bloch_min"][2], 1: mine["bloch_min"][1]}, rel=1e-5)
    code, out, err = run(["stability", "--branch", str(stored), "--d-over-h", "15.6",
                          "--blocks", "3", "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and d["stable"] is None and d["rotation"] is None
    assert d["blocks_computed"] == [3]
