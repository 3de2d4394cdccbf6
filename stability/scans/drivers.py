"""Scans of the wrinkling threshold over the problem's parameters.

``scan(base, {'tau': [0, 0.5, 1]})`` computes :func:`stability.find_threshold` at
every point of a cartesian grid of dimensionless groups (tau = mu a h / l_g^2,
Eq. 32; A = a / l_g; nu; x0 = r_ind / l_g) or, with ``sheet=``, of SI sheet
parameters, and returns a :class:`~stability.scans.table.ScanTable`.

Reproducibility.  The table a scan writes depends only on its arguments:
not on interruptions, resumption or the number of MPI ranks.  Three rules
make it so:

* Points are ordered as ``itertools.product`` of the grid values, the last
  key varying fastest.
* Continuation (``start=`` of :func:`stability.find_threshold`) follows the
  fastest-varying axis in runs ("chains") of at most ``chain`` points
  (:mod:`stability.scans.grid`).  A run's first point starts afresh, the
  others from their predecessor.  Runs, not points, are what MPI ranks share
  out.
* The start is rebuilt from the stored rows of the predecessors, never taken
  from memory, so a resumed scan continues exactly as an uninterrupted one:
  method 'newton' predicts (d_w, m_c) by the secant through the two previous
  points of the run (their rows' d_w_over_h and m_continuous against the
  scanned value; one previous point: its values), method 'sweep' starts from
  the predecessor's base state recomputed at its d_w by continuation from
  the small-lift plate.

Identity is bit for bit in every column except ``seconds`` (wall time per
point, :data:`~stability.scans.table.TIMING_COLUMNS`), which
:meth:`ScanTable.same_as` ignores.  It needs the same BLAS thread count in
every run: OpenBLAS with 1 and 2 threads gives d_w differing by up to
~1e-12 relative (measured), so run MPI ranks and the serial reference with
``OPENBLAS_NUM_THREADS=1`` (which is also the fast choice on a small
machine).
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

import basestates as bs
from basestates import Problem, Sheet
import pathfollow
from harness.blas import single_threaded
from harness.files import OutputError, check_output
from .. import eigen
from ..settings import Settings
from ..threshold import find_threshold
from . import schema
from .grid import DEFAULT_CHAIN, Point, grid_points, grid_values
from .table import ScanTable, _span, _span_int, file_format

__all__ = ["scan", "solve_point"]

#: failures of one point that are recorded in its row instead of ending the scan
POINT_ERRORS = (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError)
_TAG = 41


# ----------------------------------------------------------------- point ----

def _start_state(prev: Point, row: dict | None, settings: Settings):
    """The predecessor's base state at its threshold, rebuilt from its row by
    continuation from the small-lift plate (deterministic); None if unusable."""
    if row is None or row["error"] or row["d_w_over_h"] is None:
        return None
    try:
        return bs.branch(prev.problem, [row["d_w_over_h"]], N=settings.N_base)[-1]
    except bs.NewtonError:
        return None


def _message(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\r", " ").replace("\n", " ")
    return text[:500]


def _usable(row) -> bool:
    return row is not None and not row["error"] and row["d_w_over_h"] is not None


def _guess(point: Point, points, previous_row, earlier_row):
    """(d_w, m_c) predicted for ``point`` by the secant through the stored rows
    of its predecessors in the run (the last scanned value is the abscissa)."""
    if not _usable(previous_row):
        return None
    prev = points[point.previous]
    d1, m1 = previous_row["d_w_over_h"], previous_row["m_continuous"]
    if not _usable(earlier_row) or prev.previous is None:
        return d1, m1
    t, t1, t0 = point.values[-1][1], prev.values[-1][1], points[prev.previous].values[-1][1]
    d0, m0 = earlier_row["d_w_over_h"], earlier_row["m_continuous"]
    both = m1 is not None and m0 is not None
    near, far = (pathfollow.Point(t1, np.array([d1, m1 if both else 0.0])),
                 pathfollow.Point(t0, np.array([d0, m0 if both else 0.0])))
    d, m = pathfollow.secant(t, near, far, log=False)
    return float(d), (float(m) if both else None)


def _threshold(point: Point, start, settings: Settings, guess=None):
    """(result or None, continued, error message)."""
    try:
        res = find_threshold(point.problem, settings, start=start, guess=guess)
        return res, (start is not None or guess is not None) and res.continued, ""
    except POINT_ERRORS as exc:
        if start is None and guess is None:
            return None, False, _message(exc)
    try:                                     # the continued start failed: start afresh
        return find_threshold(point.problem, settings), False, ""
    except POINT_ERRORS as exc:
        return None, False, _message(exc)


def solve_point(point: Point, previous_row: dict | None, points, settings: Settings,
                earlier_row: dict | None = None) -> dict:
    """The row of one point, continued from its predecessors' rows if any
    (``earlier_row``: the predecessor's predecessor, for the secant)."""
    t0 = time.perf_counter()
    start = guess = None
    if point.previous is not None:
        if settings.method == "newton":
            guess = _guess(point, points, previous_row, earlier_row)
        else:
            start = _start_state(points[point.previous], previous_row, settings)
    res, continued, error = _threshold(point, start, settings, guess)
    return schema.row(point, res, continued, error, settings, time.perf_counter() - t0)


# ---------------------------------------------------------------- output ----

class _Sink:
    """Where finished rows go: nowhere, appended to a CSV, or a rewritten HDF5.

    The file is created before the first point (an OSError then is a refusal:
    OutputError, nothing computed).  A write that fails later loses nothing:
    the rows stay in memory, the scan computes on (a warning on stderr, once)
    and ``written`` is False; the command line then prints the table and
    exits 3."""

    def __init__(self, path, template: ScanTable, rows: list):
        self.path = None if path is None else Path(path)
        self.template = template
        self.rows = list(rows)
        self.fh = None
        self.written = True
        if self.path is None:
            return
        try:
            if file_format(self.path) == "csv":
                template.with_rows(self.rows).to_csv(self.path)
                self.fh = open(self.path, "a")
            else:
                template.with_rows(self.rows).to_hdf5(self.path)
        except OSError as exc:
            raise OutputError(f"--out {str(self.path)!r} cannot be written ({exc}); nothing "
                              "was computed") from None

    def _lost(self, exc) -> None:
        if self.written:
            print(f"warning: --out {str(self.path)!r} could not be written ({exc}); computing "
                  "on, the table will be printed", file=sys.stderr)
        self.written = False
        self.fh = None

    def add(self, row: dict) -> None:
        values = tuple(row[c] for c in self.template.columns)
        self.rows.append(values)
        if not self.written:
            return
        try:
            if self.fh is not None:
                self.fh.write(self.template.csv_line(values))
                self.fh.flush()
            elif self.path is not None:
                self.template.with_rows(self.rows).to_hdf5(self.path)
        except OSError as exc:
            self._lost(exc)

    def close(self, table: ScanTable | None = None) -> None:
        if self.fh is not None:
            try:
                self.fh.close()
            except OSError as exc:
                self._lost(exc)
            self.fh = None
        if table is not None and self.path is not None and self.written:
            try:
                table.write(self.path)      # canonical row order, atomically
            except OSError as exc:
                self._lost(exc)


def _show(value) -> str:
    """A setting or grid for a message: ranges of modes and long lists shortened."""
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, int) for v in value):
        return _span_int(value)
    if isinstance(value, (list, tuple)) and len(value) > 4 \
            and all(isinstance(v, float) for v in value):
        return _span(value)
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _entries(value):
    """A dict, or a tuple of (name, value) pairs, as a dict; else None."""
    if isinstance(value, dict):
        return dict(value)
    if isinstance(value, (list, tuple)) and all(
            isinstance(v, (list, tuple)) and len(v) == 2 and isinstance(v[0], str) for v in value):
        return dict(value)
    return None


def _in_order(old, new) -> bool:
    """The old values appear in ``new`` in the same order (new may add values)."""
    it = iter(new)
    return all(any(v == w for w in it) for v in old)


def _existing(path, template: ScanTable, points, resume: bool, overwrite: bool,
              retry_failed: bool = False) -> dict:
    """Rows already in ``path`` (resume), by point index; checks that the file
    can be written before anything is computed."""
    if path is None:
        if resume:
            raise ValueError("resume=True needs out= (the file to continue)")
        return {}
    path = Path(path)
    file_format(path)
    if not path.exists() or not resume:
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists: resume=True (--resume) continues it, "
                                  "overwrite=True (--overwrite) replaces it")
        check_output(path, "out", overwrite=True)
        return {}
    check_output(path, "out", overwrite=True)
    if not os.access(path, os.W_OK):
        raise OutputError(f"cannot resume {path}: the file is not writable")
    old = ScanTable.read(path)
    for name, a, b in template._meta_pairs(old):
        if name != "grid" and a != b:
            da, db = _entries(a), _entries(b)
            if da is not None and db is not None:   # name only the entries that differ
                diff = [k for k in da | db if da.get(k) != db.get(k)]
                a, b = ({k: d.get(k) for k in diff} for d in (da, db))
            raise ValueError(f"cannot resume {path}: its {name} is {_show(b)}, this scan's "
                             f"is {_show(a)} (use the same settings, or another file)")
    if old.keys != template.keys or old.columns != template.columns:
        raise ValueError(f"cannot resume {path}: it scans {', '.join(old.keys)}, this scan "
                         f"{', '.join(template.keys)}")
    for (key, new), (_, before) in zip(template.grid, old.grid):
        if not _in_order(before, new):
            raise ValueError(f"cannot resume {path}: its {key} values ({_show(before)}) are "
                             f"not in the order of this scan's ({_show(new)}): give them in "
                             "the same order (new values may be added), or use another file")
    where = {p.key: p.index for p in points}
    done = {}
    for r in old.records():
        key = old.key_of(r)
        if key not in where:
            at = ", ".join(f"{k} = {v!r}" for k, v in zip(old.keys, key))
            raise ValueError(f"cannot resume {path}: it holds the point {at}, which is "
                             "not on this grid (extend the grid or use another file)")
        if where[key] in done:
            raise ValueError(f"cannot resume {path}: the point {key} appears twice")
        if retry_failed and r["error"]:
            continue                    # computed again
        done[where[key]] = r
    return done


# ---------------------------------------------------------------- drivers ----

class _Bar:
    """The progress of a scan on stderr (tqdm): points done, failed, time left."""

    def __init__(self, done: int, total: int):
        self.failed = 0
        self.bar = tqdm(total=total, initial=done, unit="point", desc="scan",
                        file=sys.stderr, dynamic_ncols=True)

    def __call__(self, done: int, total: int, row: dict | None = None) -> None:
        if row is not None and row.get("error"):
            self.failed += 1
            self.bar.set_postfix(failed=self.failed, refresh=False)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        self.bar.close()


def _solve(p, points, rows: dict, settings) -> dict:
    """solve_point with the stored rows of its two predecessors in the run."""
    prev = rows.get(p.previous) if p.previous is not None else None
    earlier = None
    if p.previous is not None and points[p.previous].previous is not None:
        earlier = rows.get(points[p.previous].previous)
    return solve_point(p, prev, points, settings, earlier)


def _run_serial(points, rows: dict, settings, sink, report):
    total = len(points)
    for p in points:
        if p.index in rows:
            continue
        rows[p.index] = _solve(p, points, rows, settings)
        sink.add(rows[p.index])
        if report:
            report(len(rows), total, rows[p.index])


def _assign(points, rows: dict, size: int) -> list:
    """Indices to compute per rank: whole continuation runs, longest first,
    each to the least loaded rank (deterministic)."""
    runs = {}
    for p in points:
        if p.index not in rows:
            runs.setdefault(p.chain, []).append(p.index)
    load = [0] * size
    work = [[] for _ in range(size)]
    for _, idx in sorted(runs.items(), key=lambda kv: (-len(kv[1]), kv[0])):
        r = min(range(size), key=lambda k: (load[k], k))
        work[r].extend(idx)
        load[r] += len(idx)
    return [sorted(w) for w in work]


def _run_mpi(comm, points, rows: dict, settings, sink, report):
    """Every rank computes its runs (:func:`_assign`); workers send each row
    to rank 0 at once, rank 0 writes them as they come (between its own
    points) and waits for every worker's 'done'.  Messages are
    (kind, sender rank, payload) with kind 'row', 'done' or 'fail'."""
    from mpi4py import MPI
    rank, size = comm.Get_rank(), comm.Get_size()
    mine = _assign(points, rows, size)[rank]
    total = len(points)
    if rank != 0:
        try:
            for i in mine:
                p = points[i]
                rows[i] = _solve(p, points, rows, settings)
                comm.send(("row", rank, (i, rows[i])), dest=0, tag=_TAG)
        except BaseException as exc:
            comm.send(("fail", rank, _message(exc)), dest=0, tag=_TAG)
            raise
        comm.send(("done", rank, None), dest=0, tag=_TAG)
        return
    finished = 0

    def receive(block: bool) -> None:
        """Take the workers' messages: all pending ones, or (block) until every
        worker has reported that it is done."""
        nonlocal finished
        while finished < size - 1:
            if not block and not comm.Iprobe(source=MPI.ANY_SOURCE, tag=_TAG):
                return
            what, who, payload = comm.recv(source=MPI.ANY_SOURCE, tag=_TAG)
            if what == "row":
                i, row = payload
                rows[i] = row
                sink.add(row)
                if report:
                    report(len(rows), total, row)
            elif what == "done":
                finished += 1
            else:
                raise RuntimeError(f"MPI rank {who} failed: {payload}")

    for i in mine:
        p = points[i]
        rows[i] = _solve(p, points, rows, settings)
        sink.add(rows[i])
        if report:
            report(len(rows), total, rows[i])
        receive(block=False)
    receive(block=True)


def _on_root(comm, fn):
    """fn() on rank 0, its result (or exception) shared with every rank."""
    if comm is None or comm.Get_size() == 1:
        return fn()
    outcome = None
    if comm.Get_rank() == 0:
        try:
            outcome = ("ok", fn())
        except Exception as exc:            # noqa: BLE001  re-raised on every rank
            outcome = ("error", exc)
    outcome = comm.bcast(outcome, root=0)
    if outcome[0] == "error":
        raise outcome[1]
    return outcome[1]


@single_threaded
def scan(base: Problem | None, grid: dict, *, sheet: Sheet | None = None,
         settings: Settings | None = None, chain: int = DEFAULT_CHAIN, out=None,
         resume: bool = False, overwrite: bool = False, retry_failed: bool = False,
         progress=True, comm=None, **overrides) -> ScanTable:
    """Wrinkling thresholds (m*, d_w/h, d_w(m)/h) on a grid of parameters.

    Parameters
    ----------
    base : Problem
        The fixed dimensionless groups (Eq. 32: tau = mu a h / l_g^2,
        A = a / l_g, nu, x0 = r_ind / l_g).  With ``sheet`` only its ``outer``
        and ``gravity`` are used (None: the defaults).
    grid : dict
        Maps any of 'tau', 'A', 'nu', 'x0' (or, with ``sheet``, the SI
        fields of :class:`basestates.Sheet`: 'mu', 'a', 'h', 'E', ... in SI
        units) to a sequence of values.  The cartesian product is scanned,
        the last key varying fastest.  An empty dict scans the single point
        ``base`` (or ``sheet``).
    sheet : basestates.Sheet, optional
        Scan a sheet in SI units: each point's problem is
        ``dataclasses.replace(sheet, **point).problem()``; the table then has
        the columns ``l_g`` and ``d_w`` [m] too.
    settings : Settings, optional
        How every threshold is computed (:class:`stability.Settings`);
        ``**overrides`` replace some of its fields (e.g. ``N_base=64``).
    chain : int
        Longest continuation run along the last key
        (:mod:`stability.scans.grid`): 1 disables continuation; runs are the
        unit of MPI work.
    out : str or Path, optional
        ``*.csv`` or ``*.h5``.  Each finished row is written at once (CSV:
        appended and flushed; HDF5: the file rewritten atomically), so an
        interruption leaves a valid partial file; the finished file is
        rewritten in scan order.
    resume : bool
        Continue ``out``: points already in it (identified by their scanned
        parameter values; failed points included) are not recomputed.  The
        result equals that of an uninterrupted scan in every column except
        ``seconds`` (compare with :meth:`ScanTable.same_as`).
    overwrite : bool
        Replace an existing ``out`` (otherwise it is an error unless resume).
    retry_failed : bool
        With ``resume``: compute the failed points of ``out`` again (e.g.
        with another N_base, if that is what their error suggests; the
        settings must match the file's, so change what the error names by
        starting a new file).
    progress : bool or callable
        True: a progress bar on stderr (tqdm); a callable is called as
        ``progress(done, total, row)`` after each row is written (raising
        KeyboardInterrupt there interrupts the scan cleanly).
    comm : mpi4py communicator, optional
        With size > 1 the continuation runs are shared among the ranks; rank
        0 gathers the rows and writes the file, identical to a serial run
        (modulo ``seconds``).  Every rank returns the full table.

    Returns
    -------
    ScanTable
        One row per point in scan order (see :mod:`stability.scans.table`).
        A point whose threshold fails (Newton, an unresolved base state, no
        unstable mode...) is recorded with its ``error`` and empty results;
        bad input raises ValueError before anything is computed.
    """
    if base is not None and not isinstance(base, Problem):
        raise TypeError(f"base must be a basestates.Problem or None, got "
                        f"{type(base).__name__}")
    settings = Settings.make(settings, **overrides)
    eigen.require_backend(settings.backend)
    points = grid_points(base, grid, sheet, chain)
    base = Problem() if base is None else base
    template = schema.template(base, sheet, grid_values(grid, sheet), settings, chain)
    size = 1 if comm is None else comm.Get_size()
    root = comm is None or comm.Get_rank() == 0
    if retry_failed and not resume:
        raise ValueError("retry_failed=True (--retry-failed) needs resume=True (--resume)")
    done = _on_root(comm, lambda: _existing(out, template, points, resume, overwrite,
                                            retry_failed))
    rows = {i: done[i] for i in done}
    sink = _Sink(out if root else None, template,
                 [tuple(rows[i][c] for c in template.columns) for i in sorted(rows)])
    report = None
    if root and progress is True:
        report = _Bar(len(rows), len(points))
    elif root and callable(progress):
        report = progress
    try:
        if size > 1:
            _run_mpi(comm, points, rows, settings, sink, report)
        else:
            _run_serial(points, rows, settings, sink, report)
    finally:
        if isinstance(report, _Bar):
            report.close()
        sink.close()
    table = None
    if root:
        table = template.with_rows(tuple(rows[i][c] for c in template.columns)
                                   for i in sorted(rows))
        sink.close(table)
    if size > 1:
        table = comm.bcast(table, root=0)
    return table
