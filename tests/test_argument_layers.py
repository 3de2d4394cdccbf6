"""Property test of the three argument layers (basestates, stability,
postbuckling command lines): random option combinations are parsed and
validated only (the computation is replaced by a sentinel), and every one
either reaches the computation or is refused with exit 2 and a message that
names an option or a parameter, never a traceback."""
import contextlib
import io

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import basestates.cli as bs_cli
import postbuckling.cli as pb_cli
import stability.cli as st_cli
import stability.cli.threshold as st_threshold
import stability.modemap as modemap


class Computed(Exception):
    """The input was accepted: the computation would start here."""


def _stop(*args, **kwargs):
    raise Computed


VALUES = ["0", "-1", "0.3", "0.47", "0.5", "0.7", "2", "7", "33.5", "inf", "nan", "1e-310",
          "1e9", "abc", "5:9", "9:5", "12:20:3", "8:9:1", "-2:12:4"]
PROBLEM = ["--nu", "--x0", "--a-over-lg", "--tau", "--material", "--E", "--rho", "--h", "--a",
           "--mu", "--r-ind", "--g"]
COMMANDS = {
    "basestates": (bs_cli.main, [], ["--d-over-h", "4"], PROBLEM + ["--N", "--outer", "--slip",
                                                                     "--d"]),
    "threshold": (st_cli.main, ["threshold"], [],
                  PROBLEM + ["--N", "--N-base", "--modes", "--d-max", "--model", "--backend",
                             "--method", "--slip"]),
    "map": (st_cli.main, ["map"], ["--d-range", "12:20:3", "--out", "/tmp/never.png"],
            PROBLEM + ["--N", "--N-base", "--modes", "--dpi", "--d-range"]),
    "follow": (pb_cli.main, ["follow"], ["--m", "7", "--d-range", "12:14:2", "--a-over-lg",
                                         "33.5", "--tau", "0"],
               PROBLEM + ["--m", "--n-in", "--n-out", "--n-theta", "--energy-tol", "--tail-tol",
                          "--d-range", "--eigenvalues", "--slip"]),
    "pb-stability": (pb_cli.main, ["stability"], ["--m", "7", "--d-over-h", "17",
                                                  "--a-over-lg", "33.5", "--tau", "0"],
                     PROBLEM + ["--m", "--n-in", "--n-out", "--n-theta", "--d-over-h",
                                "--eigenvalues", "--backend", "--slip", "--blocks", "--branch",
                                "--out"]),
    "axisymmetric": (pb_cli.main, ["axisymmetric"], ["--d-over-h", "8", "--a-over-lg", "33.5",
                                                     "--tau", "0"],
                     PROBLEM + ["--n-in", "--n-out", "--d-over-h", "--slip"]),
    # {six}: a stored 6-fold branch whose block 3 loses stability (the fixture)
    "double": (pb_cli.main, ["double"], ["--branch", "{six}", "--d-range", "16.9"],
               ["--branch", "--d-range", "--n-theta", "--mirror", "--out", "--overwrite",
                "--resume", "--stability", "--eigenvalues", "--backend", "--json"]),
}
#: options that take no value
FLAGS = {"--overwrite", "--resume", "--stability", "--json"}
#: a value each option accepts (drawn half of the time, so that combinations
#: reach the computation as well as the refusals)
GOOD = {"--nu": "0.47", "--x0": "0.32", "--a-over-lg": "33.5", "--tau": "0", "--E": "3e5",
        "--rho": "1200", "--h": "2.7e-4", "--a": "0.104", "--mu": "0.3", "--r-ind": "1e-3",
        "--g": "9.81", "--N": "48", "--N-base": "96", "--modes": "5:9", "--d-max": "60",
        "--dpi": "100", "--d-range": "12:20:3", "--m": "7", "--n-in": "40", "--n-out": "16",
        "--n-theta": "4", "--energy-tol": "1e-2", "--tail-tol": "0.1", "--d-over-h": "8",
        "--d": "4e-3", "--eigenvalues": "4", "--blocks": "0,2",
        "--branch": "/tmp/never-a-branch.h5", "--out": "/tmp/never-pb-stability.json",
        "--backend": "scipy"}
CHOICES = {"--material": ["mold_star_15", "ecoflex_00_20", "wood"], "--outer": ["sliding", "clamped"],
           "--mirror": ["auto", "0", "pi/m", "left"],
           "--slip": ["partial", "complete", "none"], "--model": ["coupled", "paper"],
           "--backend": ["dense", "sparse", "scipy"], "--method": ["newton", "sweep"]}


@pytest.fixture(scope="module")
def six(tmp_path_factory):
    """A 6-fold branch of the a/l_g = 20 sheet stored with its Bloch
    stability, whose block 3 loses stability between its steps."""
    from dataclasses import replace
    from basestates import Problem
    from postbuckling import Settings, follow, store
    from postbuckling.secondary import along
    b = follow(Problem(nu=0.47, x0=0.32, A=20.0, tau=0.0), 6, [16.4, 16.9],
               Settings(n_in=48, n_out=16, n_theta=6, dealias=False).fixed())
    path = tmp_path_factory.mktemp("layers") / "six.h5"
    store.write(path, replace(b, bloch=along(b)))
    return str(path)


@pytest.fixture(autouse=True)
def _no_computation(monkeypatch):
    monkeypatch.setattr(bs_cli, "solve", _stop)
    monkeypatch.setattr(st_threshold, "find_threshold", _stop)
    monkeypatch.setattr(modemap, "mode_curve", _stop)
    monkeypatch.setattr(pb_cli, "follow", _stop)
    monkeypatch.setattr(pb_cli, "axisymmetric_branch", _stop)
    import postbuckling.switching as switching
    monkeypatch.setattr(switching, "follow_secondary", _stop)


@st.composite
def invocation(draw):
    name = draw(st.sampled_from(sorted(COMMANDS)))
    main, head, required, options = COMMANDS[name]
    chosen = draw(st.lists(st.sampled_from(options), max_size=5, unique=True))
    argv = list(head)
    given_opts = set(chosen)
    for i in range(0, len(required), 2):
        if required[i] not in given_opts:
            argv += required[i:i + 2]
    for opt in chosen:
        if opt in FLAGS:
            argv.append(opt)
            continue
        pool = CHOICES.get(opt) or (VALUES if draw(st.booleans()) else [GOOD[opt]])
        argv += [opt, draw(st.sampled_from(pool))]
    return name, main, argv


# the patches of _no_computation are the same for every example
@settings(max_examples=150, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=invocation())
def test_random_options_are_computed_or_refused_by_name(six, case):
    name, main, argv = case
    argv = [a.format(six=six) for a in argv]
    buf, out = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stderr(buf), contextlib.redirect_stdout(out):
            code = main(argv)
    except Computed:
        return                                   # accepted: would compute
    except SystemExit as exc:
        code = exc.code
    err = buf.getvalue()
    assert code == 2, (name, argv, code, err)
    assert err.strip(), (name, argv)
    named = "--" in err or " = " in err or "usage:" in err
    assert named, (name, argv, err)
