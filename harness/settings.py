"""One validated base for the frozen ``Settings`` of every package.

A package's Settings is a frozen dataclass deriving from
:class:`ValidatedSettings`; its numeric fields are described by three class
tables, and every one of them is checked by the same rules
(:func:`check_number`):

- ``LIMITS``: name -> (low, high), the closed range of the field (``high``
  may be ``math.inf``); ``OPEN_LOW`` names the fields whose low bound is
  excluded (a tolerance > 0, a factor > 1);
- ``INTEGERS``: the fields that are counts: an ``int`` or a numpy integer
  (never a bool, a float or a str); the others are finite numbers (``int``,
  ``float``, numpy integer or floating; never a bool or a str);
- ``HELP``: name -> what the field is, quoted in every refusal.

A value is stored as a Python ``int`` or ``float`` (numpy scalars are
normalised).  A refusal is one ``ValueError`` that starts with the field::

    n_in = '48': must be an integer in [16, 160] (Chebyshev points on the lifted patch)
    N = 6: must be an integer in [10, 256] (...): too small, must be >= 10
    N = 5000: must be an integer in [10, 256] (...): too large, at most 256; <WHY>

``WHY`` (name -> text, or a function of the value) says why the upper bound
is there.  A field whose default is None may be None (not checked here).
Rules between fields, and fields that are not numbers, are the subclass's
``_check_rules``, run after the field checks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Callable, ClassVar, Mapping

import numpy as np

__all__ = ["ValidatedSettings", "check_number"]


def _text(x) -> str:
    return str(x) if isinstance(x, int) else f"{x:g}"


def check_number(name: str, value, low, high=math.inf, *, integer: bool = False,
                 open_low: bool = False, help: str = "",
                 why: str | Callable[[float], str] = "") -> int | float:
    """``value`` as a Python int (``integer``) or float, if it is one in range.

    Parameters
    ----------
    name : str
        The field, first word of the message.
    value
        What was given.
    low, high : int or float
        The range [low, high] (``high`` may be inf).
    integer : bool
        A count: int or numpy integer; otherwise a finite number.
    open_low : bool
        ``low`` itself is excluded (value > low).
    help : str
        What the field is, quoted in the message.
    why : str or callable
        Why the upper bound (or a function of the value giving it).

    Returns
    -------
    int or float

    Raises
    ------
    ValueError
        ``"<name> = <repr>: must be <kind> in <range> (<help>)"``, with
        ``": too small, must be >= low"`` or ``": too large, at most high;
        <why>"`` when the kind is right but the value is out of range.
    """
    kinds = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    ok = isinstance(value, kinds) and not isinstance(value, (bool, np.bool_))
    if ok:
        try:
            value = int(value) if integer else float(value)
            ok = integer or math.isfinite(value)
        except OverflowError:           # an int beyond the floats
            ok = False
    kind = "an integer" if integer else "a finite number"
    where = ("(" if open_low else "[") + f"{_text(low)}, {_text(high)}" \
        + (")" if high == math.inf else "]")
    text = f"{name} = {value!r}: must be {kind} in {where}" + (f" ({help})" if help else "")
    if not ok:
        raise ValueError(text)
    if value < low or (open_low and value == low):
        raise ValueError(f"{text}: too small, must be {'>' if open_low else '>='} {_text(low)}")
    if value > high:
        why = why(value) if callable(why) else why
        raise ValueError(f"{text}: too large, at most {_text(high)}" + (f"; {why}" if why else ""))
    return value


@dataclass(frozen=True)
class ValidatedSettings:
    """Base of a frozen dataclass of settings, validated once at construction.

    A subclass sets the class tables ``LIMITS``, ``INTEGERS``, ``HELP`` (and
    optionally ``OPEN_LOW``, ``WHY``; see the module docstring) and may add
    ``_check_rules`` for what is not one number in a range.
    """

    LIMITS: ClassVar[Mapping[str, tuple]] = {}
    INTEGERS: ClassVar[frozenset] = frozenset()
    OPEN_LOW: ClassVar[frozenset] = frozenset()
    HELP: ClassVar[Mapping[str, str]] = {}
    WHY: ClassVar[Mapping[str, str | Callable]] = {}

    def __post_init__(self):
        optional = {f.name for f in fields(self) if f.default is None}
        for name, (low, high) in self.LIMITS.items():
            value = getattr(self, name)
            if value is None and name in optional:
                continue
            self._set(name, check_number(name, value, low, high,
                                         integer=name in self.INTEGERS,
                                         open_low=name in self.OPEN_LOW,
                                         help=self.HELP.get(name, ""),
                                         why=self.WHY.get(name, "")))
        self._check_rules()

    def _check_rules(self) -> None:
        """Rules between fields and fields that are not numbers (a subclass's)."""

    def _set(self, name: str, value) -> None:
        object.__setattr__(self, name, value)        # the instance is frozen

    @classmethod
    def _names(cls) -> tuple:
        return tuple(f.name for f in fields(cls))

    @classmethod
    def _refuse_unknown(cls, names) -> None:
        unknown = sorted(set(names) - set(cls._names()))
        if unknown:
            raise TypeError(f"unknown setting(s) {', '.join(unknown)}; the settings are "
                            + ", ".join(cls._names()))

    def with_(self, **changes):
        """A copy with some fields changed (validated again).

        Raises
        ------
        TypeError
            A name that is not a field.
        """
        self._refuse_unknown(changes)
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """The fields as a dict (tuples as lists: ready for JSON)."""
        values = {name: getattr(self, name) for name in self._names()}
        return {name: list(v) if isinstance(v, tuple) else v for name, v in values.items()}

    @classmethod
    def from_dict(cls, d: Mapping):
        """The settings of a :meth:`to_dict` (validated; an unknown key is a TypeError)."""
        cls._refuse_unknown(d)
        return cls(**d)
