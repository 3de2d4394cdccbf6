"""Result files: checked before computing, written atomically, never overwritten by accident.

Every command that writes a file (``--out``, ``--data``) calls
:func:`check_output` before it computes anything, so that a missing or
read-only directory, an existing file without ``--overwrite`` or a wrong
suffix is refused at once, by name; and writes with :func:`atomic_write`
(a temporary file in the same directory, moved over the target by
``os.replace``), so that an interrupted write never leaves half a file.
Files get the permissions of the umask, as ``open()`` would give them.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["OutputError", "check_output", "atomic_write", "save"]


class OutputError(ValueError):
    """An output file cannot or must not be written (names the option and the remedy)."""


def check_output(path, option: str = "--out", *, overwrite: bool = False,
                 suffixes: tuple | None = None) -> Path:
    """Refuse, before any computation, an output that cannot be written.

    Parameters
    ----------
    path : the file name
    option : the command-line option that named it (for the message)
    overwrite : an existing file may be replaced
    suffixes : the allowed suffixes (lower case, with the dot), or None

    Returns the path; raises :class:`OutputError`.
    """
    p = Path(path)
    if p.is_dir():
        raise OutputError(f"{option} {str(p)!r} is a directory: give a file name")
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise OutputError(f"{option} {str(p)!r}: name the file *{' or *'.join(suffixes)} "
                          "(the suffix sets the format)")
    directory = p.parent if str(p.parent) else Path(".")
    if not directory.is_dir():
        raise OutputError(f"{option} {str(p)!r}: the directory {str(directory)!r} does not "
                          "exist (create it first)")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {str(p)!r}: the directory {str(directory)!r} is not "
                          "writable")
    if p.exists() and not overwrite:
        raise OutputError(f"{option} {str(p)!r} exists: pass --overwrite to replace it (or "
                          "choose another name)")
    return p


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path, write) -> None:
    """Call ``write(tmp_path)``, then move the temporary file over ``path``.

    The temporary file lies in the target's directory (so ``os.replace`` is
    atomic) and gets the permissions 0666 less the umask before the move.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp",
                               dir=str(path.parent) or ".")
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def save(path, write, fallback: str, option: str = "--out") -> bool:
    """Write a computed result with :func:`atomic_write`; if that fails, never
    lose it: say why on stderr, print ``fallback`` (the result as text) on
    stdout and return False (the command lines then exit with EXIT_WRITE)."""
    import sys
    try:
        atomic_write(path, write)
        return True
    except OSError as exc:
        print(f"error: {option} {str(path)!r} could not be written ({exc}); the result "
              "follows on stdout", file=sys.stderr)
        print(fallback)
        return False
