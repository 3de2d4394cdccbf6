"""The one Settings object: defaults, validation in one place, derived settings."""
import pytest

from basestates import N_BASE_DEFAULT, N_BASE_MIN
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
