"""harness.settings: one rule set for every package's Settings (counts, numbers,
bounds, messages), and a property test that no value of any field gets past
the constructor out of its limits or fails with a message that does not start
with the field."""
import math
import re
from dataclasses import FrozenInstanceError, dataclass

import numpy as np
import pytest
from hypothesis import given, settings as hsettings, strategies as st

import postbuckling.settings as pb
import stability.settings as sb
from harness.settings import ValidatedSettings, check_number


@dataclass(frozen=True)
class Toy(ValidatedSettings):
    count: int = 4
    size: float = 0.5
    cap: int | None = None

    LIMITS = {"count": (1, 10), "size": (0.0, 1.0), "cap": (1, 100)}
    INTEGERS = frozenset({"count", "cap"})
    OPEN_LOW = frozenset({"size"})
    HELP = {"count": "things counted", "size": "how big"}
    WHY = {"count": lambda n: f"{n} would take all day"}


#: both packages' Settings and their modules (LIMITS, INTEGERS, HELP)
PACKAGES = {"stability": (sb.Settings, sb), "postbuckling": (pb.Settings, pb)}
#: "<name> = <repr>: must be <kind> in <range> (<help>)[: too small|large, ...]"
FORMAT = re.compile(r"^(?P<name>\w+) = (?P<value>.+?): must be (?P<kind>an integer|a finite "
                    r"number) in [\[(]\S+, \S+[\])] \((?P<help>.+?)\)"
                    r"(?P<tail>: too (small, must be >=? |large, at most ).*)?$")


def _fields(package, integers):
    Settings, mod = PACKAGES[package]
    return [(package, name) for name in mod.LIMITS if (name in mod.INTEGERS) == integers]


INTEGER_FIELDS = _fields("stability", True) + _fields("postbuckling", True)
NUMBER_FIELDS = _fields("stability", False) + _fields("postbuckling", False)


# ------------------------------------------------------------- the base ----

def test_messages_name_field_value_kind_range_and_help():
    cases = [
        (dict(count="4"), "count = '4': must be an integer in [1, 10] (things counted)"),
        (dict(count=0), "count = 0: must be an integer in [1, 10] (things counted): too "
                        "small, must be >= 1"),
        (dict(count=np.int64(11)), "count = 11: must be an integer in [1, 10] (things "
                                   "counted): too large, at most 10; 11 would take all day"),
        (dict(size=0), "size = 0.0: must be a finite number in (0, 1] (how big): too small, "
                       "must be > 0"),
        (dict(size=np.float64("nan")), "size = nan: must be a finite number in (0, 1] (how big)"),
        (dict(cap=0.5), "cap = 0.5: must be an integer in [1, 100]"),
    ]
    for kw, message in cases:
        with pytest.raises(ValueError) as err:
            Toy(**kw)
        assert str(err.value) == message


def test_numpy_scalars_are_stored_as_python_numbers():
    t = Toy(count=np.int32(3), size=np.float32(0.25), cap=np.uint8(7))
    assert (t.count, t.size, t.cap) == (3, 0.25, 7)
    assert (type(t.count), type(t.size), type(t.cap)) == (int, float, int)
    assert type(Toy(size=1).size) is float
    assert Toy().cap is None                    # a field whose default is None may be None


@pytest.mark.parametrize("bad", ["3", True, np.bool_(False), 3.0, np.float64(3), None, [3],
                                 1 + 0j])
def test_an_integer_is_an_int_or_numpy_integer_only(bad):
    with pytest.raises(ValueError, match=r"^count = .*: must be an integer in \[1, 10\]"):
        Toy(count=bad)


@pytest.mark.parametrize("bad", ["0.5", True, None, float("inf"), -math.inf, math.nan,
                                 np.float32("inf"), 10 ** 400])
def test_a_number_is_finite_and_not_a_bool_or_str(bad):
    with pytest.raises(ValueError, match=r"^size = .*: must be a finite number in \(0, 1\]"):
        Toy(size=bad)


def test_check_number_alone():
    assert check_number("k", np.int16(5), 1, 9, integer=True) == 5
    assert check_number("x", 2, 1) == 2.0 and type(check_number("x", 2, 1)) is float
    with pytest.raises(ValueError, match=r"^x = 1\.0: must be a finite number in \(1, inf\): "
                                         r"too small, must be > 1$"):
        check_number("x", 1, 1, open_low=True)


def test_with_to_dict_from_dict():
    t = Toy(count=np.int64(5))
    assert t.with_(size=0.75) == Toy(count=5, size=0.75) and t.size == 0.5
    with pytest.raises(ValueError, match="^size = 2.0"):
        t.with_(size=2)
    with pytest.raises(TypeError, match=r"unknown setting\(s\) colour; the settings are count"):
        t.with_(colour="red")
    assert t.to_dict() == {"count": 5, "size": 0.5, "cap": None}
    assert Toy.from_dict(t.to_dict()) == t
    with pytest.raises(TypeError, match="unknown setting"):
        Toy.from_dict({"count": 5, "colour": "red"})
    with pytest.raises(FrozenInstanceError):
        t.count = 6


# ------------------------------------------------- the two packages ----

@pytest.mark.parametrize("package, name", INTEGER_FIELDS)
@pytest.mark.parametrize("wrap", [int, np.int64, np.int32, np.uint16])
def test_numpy_integers_are_accepted_and_stored_as_int(package, name, wrap):
    Settings, mod = PACKAGES[package]
    low, high = mod.LIMITS[name]
    value = getattr(Settings(), name)
    value = max(low, min(high, 300 if value is None else value))
    s = Settings(**{name: wrap(value)})
    assert getattr(s, name) == value and type(getattr(s, name)) is int
    assert Settings.from_dict(s.to_dict()) == s


@pytest.mark.parametrize("package, name", INTEGER_FIELDS)
@pytest.mark.parametrize("bad", ["48", True, np.bool_(True), 48.0, np.float64(48.0), [48]])
def test_integer_fields_refuse_str_bool_float_by_name(package, name, bad):
    Settings, mod = PACKAGES[package]
    with pytest.raises(ValueError) as err:
        Settings(**{name: bad})
    assert str(err.value).startswith(f"{name} = {bad!r}: must be an integer in [")
    assert f"({mod.HELP[name]})" in str(err.value)


@pytest.mark.parametrize("package, name", NUMBER_FIELDS)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, np.float64("nan"),
                                 np.float32("inf"), "1.0", True, None])
def test_number_fields_refuse_nan_inf_str_bool_by_name(package, name, bad):
    Settings, mod = PACKAGES[package]
    with pytest.raises(ValueError) as err:
        Settings(**{name: bad})
    assert re.match(rf"^{name} = .+: must be a finite number in ", str(err.value))
    assert f"({mod.HELP[name]})" in str(err.value)


@pytest.mark.parametrize("package, name", NUMBER_FIELDS)
def test_numpy_floats_are_stored_as_float(package, name):
    Settings, _ = PACKAGES[package]
    value = getattr(Settings(), name)
    s = Settings(**{name: np.float64(value)})
    assert getattr(s, name) == value and type(getattr(s, name)) is float


@pytest.mark.parametrize("package, kw", [
    ("stability", dict(N="48")), ("postbuckling", dict(n_in="48")),
    ("stability", dict(N=4)), ("postbuckling", dict(n_in=8)),
    ("stability", dict(N=5000)), ("postbuckling", dict(n_in=500)),
    ("stability", dict(N=48.0)), ("postbuckling", dict(n_in=48.0)),
    ("stability", dict(N_base=True)), ("postbuckling", dict(n_theta=True)),
    ("stability", dict(ratio=1.0)), ("postbuckling", dict(tol=0.0)),
    ("stability", dict(xtol=math.nan)), ("postbuckling", dict(circle=math.nan)),
    ("stability", dict(N_base_max=64)), ("postbuckling", dict(step=100.0)),
])
def test_both_packages_refuse_in_one_format(package, kw):
    Settings, mod = PACKAGES[package]
    with pytest.raises(ValueError) as err:
        Settings(**kw)
    (name, value), = kw.items()
    m = FORMAT.match(str(err.value))
    assert m, str(err.value)
    assert m["name"] == name and m["help"] == mod.HELP[name]
    assert m["kind"] == ("an integer" if name in mod.INTEGERS else "a finite number")
    right_kind = (type(value) is int
                  or (name not in mod.INTEGERS and type(value) is float and math.isfinite(value)))
    assert bool(m["tail"]) == right_kind        # the right kind out of range: which bound


# -------------------------------------------------------- properties ----

def _junk():
    """Anything a caller might pass."""
    return st.one_of(
        st.none(), st.booleans(), st.just(np.bool_(True)), st.text(max_size=4),
        st.integers(), st.integers(-5, 2000), st.floats(),
        st.integers(-2 ** 63, 2 ** 63 - 1).map(np.int64), st.floats().map(np.float64),
        st.lists(st.integers(-3, 40), max_size=4), st.tuples(),
        st.sampled_from(sb.MODELS + sb.BACKENDS + sb.METHODS))


def _valid(mod, name):
    """A value the field alone takes (the rules between fields may still refuse it)."""
    if name in mod.LIMITS:
        low, high = mod.LIMITS[name]
        if name in mod.INTEGERS:
            ints = st.integers(low, high)
            out = st.one_of(ints, ints.map(np.int64))
            return st.one_of(st.none(), out) if name == "N_base_max" else out
        floats = st.floats(low, min(high, 1e6), exclude_min=name in getattr(mod, "OPEN_LOW", ()))
        return st.one_of(floats, floats.map(np.float64))
    return {"model": st.sampled_from(sb.MODELS), "backend": st.sampled_from(sb.BACKENDS),
            "method": st.sampled_from(sb.METHODS),
            "modes": st.lists(st.integers(2, 30), min_size=1, max_size=6, unique=True),
            "check": st.booleans(), "table": st.booleans(), "dealias": st.booleans()}[name]


def _in_limits(s, mod):
    for name, (low, high) in mod.LIMITS.items():
        v = getattr(s, name)
        if v is None and name in ("n_theta_max", "n_in_max"):     # optional: the start
            continue
        assert type(v) is (int if name in mod.INTEGERS else float), (name, v)
        assert low <= v <= high and not (name in getattr(mod, "OPEN_LOW", ()) and v == low)
    if mod is sb:
        assert s.N_base <= s.N_base_max and s.delta_lo < s.delta_max
        assert not s.check or (3 * s.N // 2 <= sb.N_MODE_MAX
                               and 3 * s.N_base_max // 2 <= sb.N_BASE_MAX)
        assert s.modes == tuple(sorted(s.modes)) and all(type(m) is int for m in s.modes)
        assert s.modes[0] >= sb.MIN_MODE[s.model] and type(s.check) is bool
    else:
        assert s.min_step <= s.step and type(s.dealias) is bool
        assert (s.n_theta_max or s.n_theta) >= s.n_theta and (s.n_in_max or s.n_in) >= s.n_in


#: fields a rule between fields may name when another one was changed
RULES = {"stability": {"N", "N_base", "N_base_max", "delta_lo", "modes"},
         "postbuckling": {"min_step", "n_theta_max", "n_in_max"}}


def _named(message, names):
    first = message.split()[0].rstrip(":")
    assert first in names, message
    return first


def _check(package, kw, changed):
    Settings, mod = PACKAGES[package]
    try:
        s = Settings(**kw)
    except (ValueError, TypeError) as err:
        named = _named(str(err), Settings._names())
        assert changed is None or named in changed | RULES[package], (kw, str(err))
    else:
        _in_limits(s, mod)


def _anything(package):
    Settings, mod = PACKAGES[package]
    return st.fixed_dictionaries({n: st.one_of(_valid(mod, n), _junk())
                                  for n in Settings._names()})


def _one_or_two_changed(package):
    """(valid values of every field, one or two of them replaced by anything)"""
    Settings, mod = PACKAGES[package]
    names = Settings._names()
    return st.tuples(st.fixed_dictionaries({n: _valid(mod, n) for n in names}),
                     st.dictionaries(st.sampled_from(names), _junk(), max_size=2))


FAST = hsettings(max_examples=200, deadline=None)


@FAST
@given(kw=_anything("stability"))
def test_any_stability_values_give_settings_in_limits_or_a_refusal_by_name(kw):
    _check("stability", kw, None)


@FAST
@given(kw=_anything("postbuckling"))
def test_any_postbuckling_values_give_settings_in_limits_or_a_refusal_by_name(kw):
    _check("postbuckling", kw, None)


@FAST
@given(draw=_one_or_two_changed("stability"))
def test_one_bad_stability_value_is_refused_by_its_name(draw):
    valid, changed = draw
    _check("stability", {**valid, **changed}, set(changed))


@FAST
@given(draw=_one_or_two_changed("postbuckling"))
def test_one_bad_postbuckling_value_is_refused_by_its_name(draw):
    valid, changed = draw
    _check("postbuckling", {**valid, **changed}, set(changed))
