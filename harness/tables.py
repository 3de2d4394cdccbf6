"""Generated Markdown tables and their comparison as numbers.

The README's validation tables are printed by the toolkit's ``validate``
commands and checked by the tests against what the README holds.  Printed
digits are not a property of the physics: a value at a rounding boundary
prints one unit differently on another machine, and an error measured at the
rounding floor is noise.  So the check reads both texts as numbers:

* the words (everything but the numbers) must be the same;
* an integer (``m = 7``, ``N = 64``) must be the same;
* a decimal printed with unit u in its last place stands for the interval
  v +- u/2; two printings of the same quantity agree when their intervals
  touch, |a - b| <= (u_a + u_b) / 2;
* a number in e-notation is an error indicator: the same, widened by the
  rounding floor, |a - b| <= (u_a + u_b) / 2 + floor; a bound ``< b`` stands
  for the interval [0, b].

A number changed by more than its printed precision therefore fails the check.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass

from .files import save

__all__ = ["markdown_table", "splice", "current", "Mismatch", "compare", "error_cell", "Block"]

#: a bound ``< 1e-08`` or a number (sign, digits, decimals, exponent)
_NUMBER = re.compile(r"<\s*(?P<bound>\d+(?:\.\d*)?(?:[eE][+-]?\d+)?)"
                     r"|(?P<num>[+-]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)")
_MARK = "\x00"


def markdown_table(header, rows) -> str:
    """A Markdown table of string rows."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def error_cell(value: float, floor: float, digits: int = 1) -> str:
    """An error indicator in e-notation, or the bound ``< floor`` at the rounding
    floor, where its digits are not reproducible from one machine to the next."""
    if not value >= 0:
        raise ValueError(f"error = {value!r}: an error indicator is a number >= 0")
    if value < floor:
        return f"< {floor:.0e}"
    return f"{value:.{digits - 1}e}"


def _block(start: str, end: str):
    return re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)


def splice(text: str, table: str, start: str, end: str) -> str:
    """``text`` with its block between the markers replaced by ``table``."""
    pattern = _block(start, end)
    if not pattern.search(text):
        raise ValueError(f"no {start} ... {end} block to replace")
    return pattern.sub(lambda _: table, text)


def current(path: str, start: str, end: str) -> str:
    """The block between the markers in the file ``path`` ('' if none)."""
    with open(path) as f:
        m = _block(start, end).search(f.read())
    return m.group(0) if m else ""


@dataclass(frozen=True)
class _Number:
    text: str
    low: float            # the interval the printing stands for
    high: float
    integer: bool
    indicator: bool       # e-notation or a bound: an error at the rounding floor


def _unit(text: str) -> float:
    mantissa, _, exponent = text.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _parse(token: re.Match) -> _Number:
    if token.group("bound") is not None:
        b = float(token.group("bound"))
        return _Number(token.group(0), 0.0, b, False, True)
    text = token.group("num")
    v, half = float(text), _unit(text) / 2
    integer = not re.search(r"[.eE]", text)
    return _Number(text, v - half, v + half, integer, "e" in text.lower())


def _words_and_numbers(line: str):
    numbers = [_parse(t) for t in _NUMBER.finditer(line)]
    return _NUMBER.sub(_MARK, line), numbers


def _agree(a: _Number, b: _Number, floor: float) -> bool:
    if a.integer or b.integer:
        return a.integer and b.integer and a.text.lstrip("+") == b.text.lstrip("+")
    slack = floor if (a.indicator and b.indicator) else 0.0
    # relative 1e-12 only absorbs the binary representation of the printed decimals
    eps = 1e-12 * max(abs(a.low), abs(a.high), abs(b.low), abs(b.high))
    return a.low <= b.high + slack + eps and b.low <= a.high + slack + eps


@dataclass(frozen=True)
class Mismatch:
    """Where two renderings of a table differ: the line number and both lines."""
    line: int
    published: str
    computed: str
    why: str

    def __str__(self) -> str:
        return (f"line {self.line}: {self.why}\n  published: {self.published}\n"
                f"  computed:  {self.computed}")


def compare(published: str, computed: str, floor: float) -> list[Mismatch]:
    """The differences between two renderings of a generated block, as numbers.

    Parameters
    ----------
    published, computed : str
        The block as the README holds it and as the command prints it now.
    floor : float
        The rounding floor of the block's error indicators (absolute): two
        e-notation numbers or bounds agree when they differ by less than their
        printed precision plus ``floor``.

    Returns
    -------
    list of Mismatch
        Empty when the two agree line by line: the same words, the same
        integers, decimals within their printed precision (see the module
        docstring).
    """
    if not floor >= 0:
        raise ValueError(f"floor = {floor!r}: must be a number >= 0")
    old, new = published.splitlines(), computed.splitlines()
    out = []
    if len(old) != len(new):
        out.append(Mismatch(min(len(old), len(new)) + 1, f"{len(old)} lines",
                            f"{len(new)} lines", "a different number of lines"))
    for i, (a, b) in enumerate(zip(old, new), start=1):
        (wa, na), (wb, nb) = _words_and_numbers(a), _words_and_numbers(b)
        if wa != wb:
            out.append(Mismatch(i, a, b, "the words differ"))
            continue
        bad = [(x.text, y.text) for x, y in zip(na, nb) if not _agree(x, y, floor)]
        if bad:
            out.append(Mismatch(i, a, b, "numbers differ beyond their printed precision: "
                                + ", ".join(f"{x} vs {y}" for x, y in bad)))
    return out


@dataclass(frozen=True)
class Block:
    """A generated block of a text file, between two marker lines.

    Parameters
    ----------
    start, end : str
        The markers (HTML comments in the README).
    floor : float
        The rounding floor of the block's error indicators (see :func:`compare`).
    """
    start: str
    end: str
    floor: float

    def published(self, path: str) -> str:
        """The block as the file ``path`` holds it ('' if none)."""
        return current(path, self.start, self.end)

    def check(self, path: str, option: str = "--write") -> None:
        """Refuse, before computing, a file the block cannot be written into
        (ValueError naming the option): missing, without the markers, or not
        writable."""
        if not os.path.isfile(path):
            raise ValueError(f"{option} {path!r}: no such file (the block is written into "
                             "an existing file between its markers)")
        if not self.published(path):
            raise ValueError(f"{option} {path!r} has no {self.start} ... {self.end} block: "
                             "add the two marker lines where the table goes")
        if not os.access(path, os.W_OK):
            raise ValueError(f"{option} {path!r} is not writable")

    def spliced(self, path: str, table: str) -> str:
        """The text of the file ``path`` with its block replaced by ``table``."""
        with open(path) as f:
            return splice(f.read(), table, self.start, self.end)

    def write(self, path: str, table: str) -> None:
        """Replace the block in the file ``path`` by ``table``."""
        text = self.spliced(path, table)
        with open(path, "w") as f:
            f.write(text)

    def save(self, path: str, table: str, option: str = "--write") -> bool:
        """Write the block into ``path`` atomically (``harness.files.save``);
        if that fails, say why, print ``table`` on stdout and return False."""
        text = self.spliced(path, table)
        return save(path, lambda tmp: tmp.write_text(text), table, option)

    def mismatches(self, path: str, table: str) -> list[Mismatch]:
        """How the block in ``path`` differs from ``table``, as numbers."""
        return compare(self.published(path), table, self.floor)
