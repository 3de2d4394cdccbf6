"""The one Settings object: defaults, validation in one place, derived settings."""
import numpy as np
import pytest

from basestates import N_BASE_DEFAULT, N_BASE_MIN
from postbuckling import Settings as PostbucklingSettings
from stability import DEFAULTS, Settings
from stability.settings import N_MODE_MIN


def test_defaults():
    s = Settings()
    assert (s.model, s.backend, s.N, s.N_base, s.check) == ("coupled", "dense", 48,
                                                             N_BASE_DEFAULT, True)
    assert s.modes == tuple(range(2, 15)) and DEFAULTS == s


def test_modes_are_validated_once_and_sorted():
    assert Settings(modes=[9, 7, 8]).modes == (7, 8, 9)
    assert Settings(modes=range(5, 8)).modes == (5, 6, 7)


@pytest.mark.parametrize("kw, words", [
    (dict(model="fancy"), ["model = 'fancy'"]),
    (dict(backend="magma"), ["backend = 'magma'"]),
    (dict(N=N_MODE_MIN - 1), [f"N = {N_MODE_MIN - 1}", f">= {N_MODE_MIN}"]),
    (dict(N=48.0), ["N = 48.0", "integer"]),
    (dict(N_base=N_BASE_MIN - 1), [f"N_base = {N_BASE_MIN - 1}", f">= {N_BASE_MIN}"]),
    (dict(modes=[]), ["modes is empty"]),
    (dict(modes=[7, 7, 8]), ["m = 7", "more than once"]),
    (dict(modes=[7.5, 8]), ["m = 7.5", "not an integer"]),
    (dict(modes=["7"]), ["m = '7'", "not an integer"]),
    (dict(modes="5:9"), ["modes = '5:9'", "sequence"]),
    (dict(modes=[1, 5]), ["m = 1", ">= 2", "model='paper'"]),
    (dict(modes=[-1, 5], model="paper"), ["m = -1", ">= 0"]),
    (dict(check="yes"), ["check = 'yes'"]),
    (dict(delta_lo=0.0), ["delta_lo = 0.0"]),
    (dict(delta_lo=250.0), ["delta_lo = 250", "delta_max = 200"]),
    (dict(method="bisect"), ["method = 'bisect'"]),
    (dict(max_step=1.0), ["max_step = 1.0", "> 1"]),
    (dict(N_base_max=64), ["N_base_max = 64", ">= 96"]),
    (dict(ratio=1.0), ["ratio = 1.0", "> 1"]),
    (dict(xtol=float("nan")), ["xtol = nan"]),
])
def test_bad_settings_name_the_field(kw, words):
    with pytest.raises(ValueError) as err:
        Settings(**kw)
    for w in words:
        assert w in str(err.value)


def test_paper_model_allows_low_modes():
    assert Settings(model="paper", modes=[0, 1, 2]).modes == (0, 1, 2)


def test_make_and_with():
    s = Settings.make(None, N=32)
    assert s.N == 32 and s.N_base == DEFAULTS.N_base
    assert Settings.make(s) is s
    assert s.with_(check=False).check is False and s.check is True
    with pytest.raises(TypeError, match="unknown setting.*N_mode"):
        Settings.make(None, N_mode=32)
    with pytest.raises(TypeError, match="stability.Settings"):
        Settings.make({"N": 32})


def test_refined_is_three_halves():
    r = Settings(N=32, N_base=64).refined()
    assert (r.N, r.N_base) == (48, 96)


def test_dict_round_trip():
    s = Settings(model="paper", N=32, modes=(3, 5), check=False)
    assert Settings.from_dict(s.to_dict()) == s


def test_slepc_settings_do_not_need_slepc_to_exist():
    """A Settings naming slepc can be built (and read from a file) anywhere; the
    solvers refuse it where SLEPc is missing (tests/test_eigen.py)."""
    assert Settings(backend="slepc").backend == "slepc"


# ----------------------------------- the shared rules (harness.settings) ----

def test_numpy_integers_and_floats_are_stored_as_python_numbers():
    s = Settings(N=np.int64(48), N_base=np.int32(64), N_base_max=np.uint16(300),
                 modes=np.arange(5, 8), delta_lo=np.float32(2.5), xtol=np.float64(1e-9))
    assert (s.N, s.N_base, s.N_base_max, s.modes) == (48, 64, 300, (5, 6, 7))
    assert {type(v) for v in (s.N, s.N_base, s.N_base_max, *s.modes)} == {int}
    assert type(s.delta_lo) is float and type(s.xtol) is float
    p = PostbucklingSettings(n_in=np.int64(48), n_theta=np.int8(4), tol=np.float64(1e-9))
    assert (p.n_in, p.n_theta) == (48, 4) and type(p.n_in) is int and type(p.n_theta) is int
    assert type(p.tol) is float


@pytest.mark.parametrize("kw, start", [
    (dict(N="48"), "N = '48': must be an integer in [10, 256] (Chebyshev points"),
    (dict(N_base="96"), "N_base = '96': must be an integer in [12, 1024]"),
    (dict(N_base_max=True), "N_base_max = True: must be an integer"),
    (dict(delta_max="200"), "delta_max = '200': must be a finite number in (0, inf)"),
    (dict(span=np.inf), "span = inf: must be a finite number in (1, inf)"),
    (dict(model=None), "model = None: choose one of"),
    (dict(model=["coupled"]), "model = ['coupled']: choose one of"),
    (dict(backend=1), "backend = 1: choose one of"),
    (dict(method=b"newton"), "method = b'newton': choose one of"),
    (dict(table=1), "table = 1: must be True or False"),
    (dict(modes=7), "modes = 7: give a sequence"),
])
def test_a_wrong_type_is_refused_by_name(kw, start):
    with pytest.raises(ValueError) as err:
        Settings(**kw)
    assert str(err.value).startswith(start)


def test_both_packages_share_the_message_format():
    with pytest.raises(ValueError) as a:
        Settings(N=4)
    with pytest.raises(ValueError) as b:
        PostbucklingSettings(n_in=8)
    assert str(a.value) == ("N = 4: must be an integer in [10, 256] (Chebyshev points of the "
                            "mode f and phi): too small, must be >= 10")
    assert str(b.value) == ("n_in = 8: must be an integer in [16, 160] (Chebyshev points on "
                            "the lifted patch): too small, must be >= 16")
    with pytest.raises(ValueError, match=r"^n_in = 48\.0: must be an integer in \[16, 160\]"):
        PostbucklingSettings(n_in=48.0)


def test_the_refined_settings_of_a_checked_run_are_valid():
    """N <= 170 and N_base <= 682 pass the check's limits; their 3/2 refinement
    (which is not checked again) used to be refused."""
    r = Settings(N=170, N_base=682).refined()
    assert (r.N, r.N_base, r.check) == (255, 1023, False)
    assert Settings(N=120).refined().N == 180


def test_a_default_N_base_max_follows_a_new_N_base():
    assert Settings.make(None, N_base=300).N_base_max == 300
    assert DEFAULTS.with_(N_base=64).N_base_max == 256
    assert Settings(N_base=400).with_(N_base=300).N_base_max == 300
    s = Settings(N_base_max=512)
    assert s.with_(N_base=300).N_base_max == 512               # given: kept
    with pytest.raises(ValueError, match=r"^N_base_max = 256: .* too small, must be >= 300"):
        Settings(N_base_max=256, N_base=300)
