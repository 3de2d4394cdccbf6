"""The command-line option layer every command of the toolkit uses.

Exit codes (one table for every command, README "Exit codes"), ``fail``,
numbers that also read 'inf' (:func:`parse_float`), ``parse_args`` that lets
a negative number follow its option after a space, and the one parser of
every ``a:b[:n]`` range option (:func:`parse_range`, :func:`range_type`).
Nothing here knows the physics: the problem options are
``basestates.arguments``, the solver options each package's own.
"""
from __future__ import annotations

import argparse
import contextlib
import errno
import functools
import math
import os
import sys

import numpy as np

__all__ = ["printing_guarded", "MAX_VALUES", "EXIT_OK", "EXIT_NOT_CONVERGED", "EXIT_BAD_INPUT", "EXIT_WRITE",
           "EXIT_INTERRUPTED", "parse_float", "fail", "parse_args", "parse_range",
           "range_type", "ComputationFailed", "Refused", "computing"]

#: exit codes of every command line of the toolkit (README, "Exit codes")
EXIT_OK = 0
EXIT_NOT_CONVERGED = 1          # computed, but not converged (or some scan points failed)
EXIT_BAD_INPUT = 2              # refused: bad input, options, files (or Refused on the way)
EXIT_WRITE = 3                  # computed, but the output file could not be written
EXIT_INTERRUPTED = 130          # Ctrl-C


def parse_float(text: str) -> float:
    """A float that also reads 'inf'."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number (use 'inf' for infinity)")


def fail(message: str, code: int = EXIT_BAD_INPUT) -> None:
    """Print ``error: message`` on stderr and exit with ``code``."""
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(code)


def _takes_value(parser: argparse.ArgumentParser, option: str) -> bool:
    for action in parser._actions:
        for sub in getattr(action, "choices", None) or {}:
            if isinstance(action, argparse._SubParsersAction):
                if _takes_value(action.choices[sub], option):
                    return True
        if option in action.option_strings and action.nargs != 0:
            return True
    return False


def parse_args(parser: argparse.ArgumentParser, argv=None):
    """``parser.parse_args`` that accepts a negative number after a space.

    argparse takes ``--h -2.7e-4`` for two options (a number with an exponent
    does not look negative to it), and so a range ``--d-range -2:12:4``; such
    a pair is joined to ``--h=-2.7e-4`` first, so that the value reaches the
    validation that names it.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if (tok.startswith("--") and "=" not in tok and i + 1 < len(argv)
                and argv[i + 1].startswith("-") and _is_number(argv[i + 1])
                and _takes_value(parser, tok)):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return parser.parse_args(out)


def _is_number(text: str) -> bool:
    """A number, or a range / list of numbers ('-2:12:4', '-1,3')."""
    try:
        for part in text.replace(",", ":").split(":"):
            float(part)
        return True
    except ValueError:
        return False


#: the most values one range option may hold (a request's cost is refused
#: before anything is allocated or computed)
MAX_VALUES = 10_000

_HOW = {
    "values": "give a number, start:stop:count (count >= 2 values, both ends included) "
              "or a comma list",
    "modes": "give first:last (inclusive) or a comma list of integers",
    "span": "give start:stop:count, e.g. 8:26:19 (from 8 to 26, 19 points)",
}


def _items(text: str, bad):
    items = text.split(",")
    if len(items) > MAX_VALUES:
        raise bad(f"{len(items)} values: at most {MAX_VALUES}")
    return items


def parse_range(text: str, option: str, kind: str = "values"):
    """Parse the ``a:b[:n]`` syntax of every range option.

    kind 'values' : 'start:stop:count' (count >= 2, both ends included), a
        comma list or one number ('inf' allowed) -> tuple of floats
    kind 'modes'  : 'first:last' (inclusive) or a comma list -> tuple of ints
    kind 'span'   : 'start:stop:count' with 0 < start < stop -> (start, stop, count)

    Raises argparse.ArgumentTypeError naming the option.
    """
    def bad(why=None):
        return argparse.ArgumentTypeError(f"{option} {text!r}: {why or _HOW[kind]}")

    parts = text.split(":")
    try:
        if kind == "modes":
            if len(parts) == 2:
                a, b = int(parts[0]), int(parts[1])
                if b < a:
                    raise bad(f"the last mode {b} is below the first {a}")
                if b - a + 1 > MAX_VALUES:
                    raise bad(f"{b - a + 1} modes: at most {MAX_VALUES}")
                return tuple(range(a, b + 1))
            if len(parts) != 1:
                raise bad()
            return tuple(int(t) for t in _items(text, bad))
        if len(parts) == 3:
            start, stop, count = parse_float(parts[0]), parse_float(parts[1]), int(parts[2])
        elif len(parts) == 1 and kind == "values":
            values = tuple(parse_float(t) for t in _items(text, bad))
            if any(math.isnan(v) for v in values):
                raise bad("NaN is not a value")
            return values
        else:
            raise bad()
    except ValueError:
        raise bad() from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise bad("a range needs finite ends")
    if count < 2:
        raise bad(f"the count {count} must be >= 2 (give one number for a single value)")
    if count > MAX_VALUES:
        raise bad(f"the count {count} exceeds {MAX_VALUES} values")
    if kind == "span":
        if not 0 < start < stop:
            raise bad("need 0 < start < stop")
        return start, stop, count
    return tuple(float(v) for v in np.linspace(start, stop, count))


def range_type(option: str, kind: str = "values"):
    """An argparse ``type=`` for :func:`parse_range`."""
    def convert(text: str):
        return parse_range(text, option, kind)
    convert.__name__ = kind             # argparse names the type in some messages
    return convert


class ComputationFailed(RuntimeError):
    """The input was accepted and the computation ran, but gave no result
    (exit 1, EXIT_NOT_CONVERGED): a ValueError raised while computing."""


#: the errors of a write to a full or failing device
_FULL = (errno.ENOSPC, errno.EDQUOT, errno.EIO, errno.EFBIG)


def printing_guarded(main):
    """A command line's ``main`` whose standard output may fail: a closed pipe
    (``... | head``) ends it quietly with its own exit code 0, any other
    OSError on stdout (a full disk) with exit 3 and the reason on stderr."""
    @functools.wraps(main)
    def guarded(argv=None):
        try:
            code = main(argv)
            sys.stdout.flush()                  # a buffered write fails here, not at exit
            return code
        except BrokenPipeError:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_OK
        except OSError as exc:
            if exc.filename is not None or exc.errno not in _FULL:   # not stdout failing
                raise
            print(f"error: the output could not be written ({exc})", file=sys.stderr)
            return EXIT_WRITE
    return guarded


class Refused(ValueError):
    """A refusal that only the computation can find (an input outside the
    model, seen on the way): exit 2 like any refusal, not a failed computation."""


@contextlib.contextmanager
def computing():
    """The computing phase of a command: everything before it validates the
    input (a ValueError there is a refusal, exit 2), a ValueError raised
    inside it is a failed computation (:class:`ComputationFailed`, exit 1),
    unless it is :class:`Refused`."""
    try:
        yield
    except Refused:
        raise
    except ValueError as exc:
        raise ComputationFailed(str(exc)) from exc
