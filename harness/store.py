"""The one HDF5 store of the toolkit: result files that are whole or absent,
and readable back with a clear refusal of anything else.

:func:`write` fills a new HDF5 file through a callback and moves it over the
target atomically (``harness.files.atomic_write``), so an interrupted run
leaves the previous file or none; every result file (scan tables, branches)
is written this way and may be rewritten after every finished point, which
is what makes ``--resume`` possible.  :func:`opened` opens one for reading
and refuses, by file name, what is not HDF5 or not of the expected
``format`` attribute.  Structured attributes are JSON (:func:`set_json`,
:func:`get_json`, the toolkit's JSON convention: infinity as "inf").
"""
from __future__ import annotations

import contextlib
import json

from .files import atomic_write
from .jsonable import jsonable

__all__ = ["h5py", "create", "write", "opened", "set_json", "get_json", "SIGNATURE"]

#: the first eight bytes of every HDF5 file
SIGNATURE = b"\x89HDF\r\n\x1a\n"


def h5py():
    """The h5py module (ImportError with the install hint if it is missing)."""
    try:
        import h5py as module
    except ImportError as exc:
        raise ImportError("HDF5 files need h5py: pip install h5py; or write .csv where the "
                          "command offers it") from exc
    return module


def create(path, fill) -> None:
    """Create the HDF5 file ``path`` (in place): ``fill(f)`` writes into the
    open h5py.File, insertion order kept."""
    with h5py().File(path, "w", track_order=True) as f:
        fill(f)


def write(path, fill) -> None:
    """:func:`create` atomically: a temporary file, then moved over ``path``."""
    atomic_write(path, lambda tmp: create(tmp, fill))


@contextlib.contextmanager
def opened(path, kind: str, format: str | None = None):
    """The HDF5 file ``path`` open for reading.

    Raises ValueError naming the file when it is not HDF5, or (with
    ``format``) when its ``format`` attribute is another: ``kind`` says what
    was expected ("a postbuckling branch file").
    """
    h5 = h5py()
    try:
        f = h5.File(path, "r")
    except OSError as exc:
        raise ValueError(f"{str(path)!r} is not an HDF5 file ({exc}); expected {kind}") from None
    with f:
        if format is not None and f.attrs.get("format") != format:
            raise ValueError(f"{str(path)!r} is not {kind} (format {f.attrs.get('format')!r}, "
                             f"expected {format!r})")
        yield f


def set_json(attrs, key: str, value) -> None:
    """Store ``value`` as a JSON attribute (the toolkit's convention)."""
    attrs[key] = json.dumps(jsonable(value), sort_keys=isinstance(value, dict))


def get_json(attrs, key: str):
    """The JSON attribute ``key``."""
    return json.loads(attrs[key])
