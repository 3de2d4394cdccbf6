"""python -m postbuckling double: the period-doubled branch from a stored
branch; bad input refused by name before computing (exit 2), an unresolved
result exit 1, the JSON and its file."""
import json

import pytest

from basestates import Problem
from postbuckling import Settings, follow, store
from postbuckling.cli import main
from postbuckling.secondary import along

from cli_helpers import run as run_main

P20 = Problem(nu=0.47, x0=0.32, A=20.0, tau=0.0)
COARSE = Settings(n_in=48, n_out=16, n_theta=6, dealias=False).fixed()


def run(argv, capsys):
    return run_main(main, argv, capsys)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A 6-fold branch of the a/l_g = 20 sheet whose block 3 loses stability
    between its two steps, with and without its Bloch stability, and a 7-fold
    one of the same sheet (no block m/2)."""
    d = tmp_path_factory.mktemp("double")
    b = follow(P20, 6, [16.4, 16.9], COARSE)
    store.write(d / "plain.h5", b)
    from dataclasses import replace
    store.write(d / "six.h5", replace(b, bloch=along(b)))
    seven = follow(P20, 7, [16.0, 16.5], COARSE)
    store.write(d / "seven.h5", replace(seven, bloch=along(seven, locating=False)))
    return d


@pytest.mark.parametrize("argv, words", [
    (["--branch", "{d}/none.h5", "--d-range", "16.9"], ["--branch", "does not exist"]),
    (["--branch", "{d}/plain.h5", "--d-range", "16.9"], ["no Bloch stability", "--stability"]),
    (["--branch", "{d}/seven.h5", "--d-range", "16.9"], ["no loss of stability in block j = m/2",
                                                        "period doubling needs one"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--n-theta", "8"],
     ["n_theta = 8", "at least twice", "(12)"]),
    (["--branch", "{d}/six.h5", "--d-range", "17,16.9"], ["d_range", "increase"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--out", "{d}/x.csv"], ["--out", ".json"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--out", "{d}/plain.h5"], ["--out"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--mirror", "left"], ["--mirror"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--resume"], ["--resume needs --out"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--resume", "--out", "{d}/x.json"],
     ["--out", "*.h5"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--resume", "--out", "{d}/x.h5"],
     ["--resume", "does not exist"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--resume", "--overwrite", "--out",
      "{d}/plain.h5"], ["--resume continues FILE, --overwrite replaces it"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--resume", "--out", "{d}/plain.h5"],
     ["plain.h5", "is not a postbuckling secondary-branch file"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--eigenvalues", "4"],
     ["--eigenvalues applies to the Bloch stability", "add --stability"]),
    (["--branch", "{d}/six.h5", "--d-range", "16.9", "--stability", "--eigenvalues", "0"],
     ["--eigenvalues 0", "between 1 and"]),
])
def test_bad_input_is_refused_by_name_before_computing(files, capsys, argv, words):
    code, out, err = run(["double"] + [a.format(d=files) for a in argv], capsys)
    assert code == 2, err
    for w in words:
        assert w in err, (w, err)
    assert out == ""


def test_double_reports_the_doubled_branch_and_saves_it(files, capsys, tmp_path):
    """At the coarse grid the new branch's states are unresolved: the JSON
    and its file say what was computed, exit 1 names the indicator; with
    --stability, the 3-fold state's own Bloch blocks j = 0, 1 per step."""
    out_file = tmp_path / "doubled.json"
    code, out, err = run(["double", "--branch", str(files / "six.h5"), "--d-range", "16.9",
                          "--json", "--out", str(out_file), "--no-progress", "--stability"],
                         capsys)
    assert code == 1 and "not resolved" in err and "raise --n-theta" in err
    d = json.loads(out)
    assert json.loads(out_file.read_text()) == d
    assert d["symmetry"] == 3 and d["harmonic"] == 3 and d["supercritical"]
    assert 16.4 < d["d_over_h"] < 16.9 and d["grid"] == [48, 16, 12]
    (step,) = d["steps"]
    assert step["d_over_h"] == 16.9 and step["stable"] and not step["converged"]
    (own,) = d["bloch"]["steps"]
    assert own["d_over_h"] == 16.9 and len(own["bloch_min"]) == 2       # j = 0, 1 of m = 3
    assert own["stable"] == all(v > 0 for v in own["bloch_min"])
    code, _, err = run(["double", "--branch", str(files / "six.h5"), "--d-range", "16.9",
                        "--out", str(out_file)], capsys)
    assert code == 2 and "--overwrite" in err          # never overwritten silently


def test_double_stores_its_states_resumes_and_hands_them_to_stability(files, capsys, tmp_path):
    """--out FILE.h5: the new branch with its states, written after every
    step; --resume of a file that holds every requested lift computes
    nothing new and gives the same branch; another --d-range is refused by
    name; stability --branch FILE.h5 reads its m/2-fold states."""
    h5 = tmp_path / "doubled.h5"
    argv = ["double", "--branch", str(files / "six.h5"), "--d-range", "16.8,16.9", "--json",
            "--no-progress"]
    code, out, err = run(argv + ["--out", str(h5)], capsys)
    assert code == 1 and "not resolved" in err             # the coarse grid
    d = json.loads(out)
    assert store.read_secondary(h5).to_dict() == d
    code, again, err = run(argv + ["--out", str(h5), "--resume"], capsys)
    assert code == 1 and json.loads(again) == d
    code, text, _ = run([a for a in argv if a != "--json"] + ["--out", str(h5), "--resume"],
                        capsys)
    assert code == 1 and "3-fold branch from the grid 48/16/12" in text
    rows = [line.split() for line in text.splitlines() if line.split()[:1] == ["16.9"]]
    assert len(rows) == 1 and rows[0][-1] == "48/16/12"        # each step's own grid
    code, _, err = run(["double", "--branch", str(files / "six.h5"), "--d-range", "16.85,16.9",
                        "--out", str(h5), "--resume", "--no-progress"], capsys)
    assert code == 2 and "resume: the stored branch" in err and "d-range" in err
    code, out, err = run(["stability", "--branch", str(h5), "--d-over-h", "16.9", "--blocks",
                          "0", "--json"], capsys)
    s = json.loads(out)
    assert s["m"] == 3 and s["state"]["F_tilde"] == pytest.approx(d["steps"][1]["F_tilde"],
                                                                    rel=1e-12)
