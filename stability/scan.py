"""Scans of the wrinkling threshold over the problem's parameters.

``scan(base, {'tau': [0, 0.5, 1]})`` computes :func:`stability.threshold` at
every point of a cartesian grid of dimensionless groups (tau = mu a h / l_g^2,
Eq. 32; A = a / l_g; nu; x0 = r_ind / l_g) or, with ``sheet=``, of SI sheet
parameters, and returns a :class:`~stability.scantable.ScanTable`.

Reproducibility.  The table a scan writes depends only on its arguments:
not on interruptions, resumption or the number of MPI ranks.  Three rules
make it so:

* Points are ordered as ``itertools.product`` of the grid values, the last
  key varying fastest.
* Continuation (``hint=`` of :func:`stability.threshold`) follows the
  fastest-varying axis in runs ("chains") of at most ``chain`` points: each
  line of the grid along the last key is cut into ``ceil(n / chain)``
  contiguous runs of near-equal length.  A run's first point starts afresh,
  the others from their predecessor.  Runs, not points, are what MPI ranks
  share out.
* The hint is rebuilt from the predecessor's stored row (its m, d_w(m) and a
  base state recomputed at its d_w by continuation from the small-lift
  plate), never taken from memory, so a resumed scan continues exactly as an
  uninterrupted one.

Identity is bit for bit in every column except ``seconds`` (wall time per
point, :data:`~stability.scantable.TIMING_COLUMNS`), which
:meth:`ScanTable.same_as` ignores.  It needs the same BLAS thread count in
every run: OpenBLAS with 1 and 2 threads gives d_w differing by up to
~1e-12 relative (measured), so run MPI ranks and the serial reference with
``OPENBLAS_NUM_THREADS=1`` (which is also the fast choice on a small
machine).
"""
from __future__ import annotations

import itertools
import math
import sys
import time
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

import basestates as bs
from basestates import Problem, Sheet
from basestates.blas import single_threaded
from .eigen import BACKENDS, SlepcMissing, slepc_available
from .operator import DEFAULT_MODEL, MIN_N, MODELS
from .scantable import ScanTable, file_format
from .threshold import DEFAULT_MODES, ModeThreshold, ThresholdResult, threshold

__all__ = ["scan", "grid_points", "Point", "ScanTable", "PROBLEM_KEYS", "SHEET_KEYS",
           "DEFAULT_CHAIN", "ProgressBar"]

#: dimensionless groups a Problem scan may vary
PROBLEM_KEYS = ("tau", "A", "nu", "x0")
#: SI parameters a Sheet scan may vary
SHEET_KEYS = tuple(f.name for f in fields(Sheet))
#: the longest continuation run (see the module docstring)
DEFAULT_CHAIN = 4
#: failures of one point that are recorded in its row instead of ending the scan
POINT_ERRORS = (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError)
_TAG = 41


# ------------------------------------------------------------------ grid ----

@dataclass(frozen=True)
class Point:
    """One point of the scan.

    Attributes
    ----------
    index : int          position in scan order
    values : tuple of (key, float)  the scanned parameters
    problem : Problem    the dimensionless problem of the point
    sheet : Sheet or None  the SI sheet (sheet scans)
    chain : int          the continuation run it belongs to
    previous : int or None  index of its predecessor in that run
    """

    index: int
    values: tuple
    problem: Problem
    sheet: Sheet | None
    chain: int
    previous: int | None

    @property
    def key(self) -> tuple:
        return tuple(v for _, v in self.values)


def _grid_values(grid: dict, allowed: tuple, kind: str) -> tuple:
    """Validated (key, tuple of floats) pairs, in the grid's key order."""
    if not isinstance(grid, dict):
        raise TypeError("grid must be a dict {parameter: sequence of values}")
    out = []
    for key, values in grid.items():
        if key not in allowed:
            other = ("; pass sheet= to scan the SI parameters " + ", ".join(SHEET_KEYS)
                     if kind == "problem" else
                     "; with a sheet scan its SI parameters (tau follows from mu, a, h)")
            raise ValueError(f"grid key {key!r}: a {kind} scan varies {', '.join(allowed)}"
                             + other)
        if isinstance(values, (str, bytes)):
            raise ValueError(f"grid[{key!r}] = {values!r}: give a sequence of numbers")
        try:
            vals = tuple(float(v) for v in np.atleast_1d(np.asarray(values, dtype=float)))
        except (TypeError, ValueError):
            raise ValueError(f"grid[{key!r}] = {values!r}: give a sequence of numbers") \
                from None
        if not vals:
            raise ValueError(f"grid[{key!r}] is empty")
        if any(math.isnan(v) for v in vals):
            raise ValueError(f"grid[{key!r}] contains NaN")
        if len(set(vals)) != len(vals):
            raise ValueError(f"grid[{key!r}] = {vals}: repeated values")
        out.append((key, vals))
    return tuple(out)


def _runs(n: int, chain: int) -> list:
    """Lengths of the continuation runs of a line of n points."""
    k = math.ceil(n / chain)
    q, r = divmod(n, k)
    return [q + 1] * r + [q] * (k - r)


def _point_problem(base: Problem, sheet: Sheet | None, values: dict):
    if sheet is None:
        return replace(base, **values), None
    s = replace(sheet, **values)
    p = s.problem(outer=base.outer)
    return (replace(p, gravity=base.gravity) if base.gravity != p.gravity else p), s


def grid_points(base: Problem | None, grid: dict, sheet: Sheet | None = None,
                chain: int = DEFAULT_CHAIN) -> tuple:
    """The scan's points in order, with their continuation runs.

    Parameters
    ----------
    base : Problem        fixed groups (with a sheet only ``outer`` and
                          ``gravity`` are used; None means Problem())
    grid : dict           key -> sequence of values (last key fastest)
    sheet : Sheet, optional  scan SI parameters: each point's problem is
                          ``dataclasses.replace(sheet, **point).problem()``
    chain : int           longest continuation run, >= 1

    Raises ValueError naming the parameter (and the point) on bad input.
    """
    if not (isinstance(chain, (int, np.integer)) and chain >= 1):
        raise ValueError(f"chain = {chain!r}: the continuation run length must be an "
                         "integer >= 1 (1 = no continuation)")
    base = Problem() if base is None else base
    kind = "problem" if sheet is None else "sheet"
    items = _grid_values(grid, PROBLEM_KEYS if sheet is None else SHEET_KEYS, kind)
    keys = [k for k, _ in items]
    line = len(items[-1][1]) if items else 1
    lengths = _runs(line, chain)
    starts = [sum(lengths[:r]) for r in range(len(lengths))]
    run_at = [(r, starts[r]) for r, n in enumerate(lengths) for _ in range(n)]  # per position
    points = []
    for i, combo in enumerate(itertools.product(*(v for _, v in items))):
        values = dict(zip(keys, combo))
        try:
            problem, s = _point_problem(base, sheet, values)
        except ValueError as exc:
            at = ", ".join(f"{k} = {v:g}" for k, v in values.items())
            raise ValueError(f"grid point {at}: {exc}") from None
        j, pos = divmod(i, line)            # line number, position in the line
        run, start = run_at[pos]
        previous = i - 1 if pos > start else None
        points.append(Point(index=i, values=tuple(values.items()), problem=problem,
                            sheet=s, chain=j * len(lengths) + run, previous=previous))
    return tuple(points)


# -------------------------------------------------------------- settings ----

@dataclass(frozen=True)
class _Settings:
    model: str
    backend: str
    N: int
    N_base: int
    modes: tuple
    check: bool

    def threshold_kw(self) -> dict:
        return dict(modes=self.modes, model=self.model, N=self.N, N_base=self.N_base,
                    backend=self.backend, check=self.check)


def _settings(model, backend, N, N_base, modes, check) -> _Settings:
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: choose one of {MODELS}")
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r}: choose one of {BACKENDS}")
    if backend == "slepc" and not slepc_available():
        raise SlepcMissing("backend 'slepc' needs slepc4py and petsc4py; use 'dense'")
    for name, n in (("N", N), ("N_base", N_base)):
        if not (isinstance(n, (int, np.integer)) and n >= MIN_N):
            raise ValueError(f"{name} = {n!r}: need an integer >= {MIN_N}")
    try:
        modes = tuple(int(m) for m in modes)
    except (TypeError, ValueError):
        raise ValueError(f"modes = {modes!r}: give a sequence of integers") from None
    if not modes:
        raise ValueError("modes is empty")
    if len(set(modes)) != len(modes):
        raise ValueError(f"modes = {modes}: repeated modes")
    low = 2 if model == "coupled" else 0
    if min(modes) < low:
        raise ValueError(f"modes = {modes}: model {model!r} needs every m >= {low}")
    return _Settings(model, backend, int(N), int(N_base), modes, bool(check))


def _columns(kind: str, keys: tuple, modes: tuple) -> tuple:
    """(names, types) of the table."""
    params = list(keys)
    extra = ("tau", "A", "nu", "x0") + (("l_g",) if kind == "sheet" else ())
    params += [k for k in extra if k not in params]
    cols = [(p, "float") for p in params]
    cols += [("m", "int"), ("d_w_over_h", "float")]
    if kind == "sheet":
        cols.append(("d_w", "float"))
    cols += [("m_continuous", "float"), ("R_over_lg", "float")]
    cols += [(f"d_w_m{m}", "float") for m in modes]
    cols += [("converged", "bool"), ("drift", "float"), ("resolution_change", "float"),
             ("continued", "bool"), ("error", "str"), ("backend", "str"), ("model", "str"),
             ("N", "int"), ("N_base", "int"), ("seconds", "float")]
    return tuple(c for c, _ in cols), tuple(t for _, t in cols)


def _template(base, sheet, items, settings, chain) -> ScanTable:
    kind = "problem" if sheet is None else "sheet"
    keys = tuple(k for k, _ in items)
    names, types = _columns(kind, keys, settings.modes)
    src = base if sheet is None else sheet
    fixed = [(f.name, getattr(src, f.name)) for f in fields(src) if f.name not in keys]
    if sheet is not None:
        fixed += [("outer", base.outer), ("gravity", base.gravity)]
    fixed = tuple((k, float(v) if isinstance(v, (int, float)) else v) for k, v in fixed)
    return ScanTable(columns=names, types=types, rows=(), grid=items, fixed=fixed, kind=kind,
                     model=settings.model, backend=settings.backend, N=settings.N,
                     N_base=settings.N_base, modes=settings.modes, check=settings.check,
                     chain=int(chain), version=bs.__version__)


# ----------------------------------------------------------------- point ----

def _hint(prev: Point, row: dict, settings: _Settings):
    """The predecessor's threshold rebuilt from its row (None if unusable).

    Only d_w and the base state at d_w are used by :func:`threshold`; the
    base state is recomputed deterministically by continuation in delta.
    """
    if row is None or row["error"] or row["d_w_over_h"] is None:
        return None
    d_w = row["d_w_over_h"]
    try:
        state = bs.continuation(prev.problem, [d_w], n=settings.N_base)[-1]
    except bs.NewtonError:
        return None
    modes = tuple(ModeThreshold(m, row[f"d_w_m{m}"]) for m in settings.modes)
    return ThresholdResult(problem=prev.problem, m=row["m"], d_w_over_h=d_w, modes=modes,
                           eigenpair=None, base_state=state, model=settings.model,
                           backend=settings.backend, N=settings.N, N_base=settings.N_base,
                           m_continuous=row["m_continuous"])


def _message(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\r", " ").replace("\n", " ")
    return text[:500]


def _threshold(point: Point, hint, settings: _Settings):
    """(result or None, continued, error message)."""
    try:
        return threshold(point.problem, hint=hint, **settings.threshold_kw()), \
            hint is not None, ""
    except POINT_ERRORS as exc:
        if hint is None:
            return None, False, _message(exc)
    try:                                     # the hinted start failed: start afresh
        return threshold(point.problem, **settings.threshold_kw()), False, ""
    except POINT_ERRORS as exc:
        return None, False, _message(exc)


def _row(point: Point, res, continued, error, settings, seconds) -> dict:
    p = point.problem
    row = dict(point.values)
    row.update(tau=p.tau, A=p.A, nu=p.nu, x0=p.x0)
    if point.sheet is not None:
        row.update((k, getattr(point.sheet, k)) for k, _ in point.values)
        row["l_g"] = point.sheet.l_g
    ok = res is not None
    per_mode = {t.m: t.d_w_over_h for t in res.modes} if ok else {}
    row.update(m=res.m if ok else None, d_w_over_h=res.d_w_over_h if ok else None,
               m_continuous=res.m_continuous if ok else None,
               R_over_lg=res.base_state.X if ok else None,
               converged=res.converged if ok else False,
               drift=res.drift if ok else None,
               resolution_change=res.resolution_change if ok else None,
               continued=continued, error=error, backend=settings.backend,
               model=settings.model, N=settings.N, N_base=settings.N_base,
               seconds=float(seconds))
    if point.sheet is not None:
        row["d_w"] = res.d_w_over_h * point.sheet.h if ok else None
    for m in settings.modes:
        row[f"d_w_m{m}"] = per_mode.get(m)
    return {k: (float(v) if isinstance(v, (float, np.floating)) else v)
            for k, v in row.items()}


def solve_point(point: Point, previous_row: dict | None, points, settings) -> dict:
    """The row of one point, continued from its predecessor's row if any."""
    t0 = time.perf_counter()
    hint = None
    if point.previous is not None:
        hint = _hint(points[point.previous], previous_row, settings)
    res, continued, error = _threshold(point, hint, settings)
    return _row(point, res, continued, error, settings, time.perf_counter() - t0)


# ------------------------------------------------------------- progress ----

class ProgressBar:
    """A one-line progress bar on stderr: points done / total, time left.

    Call as ``bar(done, total, row)`` after each point; ``bar.close()`` ends
    the line.  The estimate counts only points computed in this run.
    """

    def __init__(self, stream=None, width: int = 24):
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.t0 = time.monotonic()
        self.first = None
        self.computed = 0
        self.failed = 0
        self._open = False

    def start(self, done: int, total: int) -> None:
        self.first = done
        self._draw(done, total)

    def __call__(self, done: int, total: int, row: dict | None = None) -> None:
        if self.first is None:
            self.first = done - 1
        self.computed = done - self.first
        if row is not None and row.get("error"):
            self.failed += 1
        self._draw(done, total)

    def _draw(self, done, total):
        frac = done / total if total else 1.0
        full = int(round(frac * self.width))
        elapsed = time.monotonic() - self.t0
        left = "?"
        if self.computed:
            left = _clock(elapsed / self.computed * (total - done))
        fail = f", {self.failed} failed" if self.failed else ""
        line = (f"scan [{'#' * full}{'.' * (self.width - full)}] {done}/{total} points"
                f"{fail}  elapsed {_clock(elapsed)}  left ~{left}")
        tty = getattr(self.stream, "isatty", lambda: False)()
        self.stream.write(("\r" + line + "\033[K") if tty else line + "\n")
        self.stream.flush()
        self._open = tty

    def close(self) -> None:
        if self._open:
            self.stream.write("\n")
            self.stream.flush()
            self._open = False


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, s = divmod(s, 3600)
    m, s = divmod(s, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


# ---------------------------------------------------------------- output ----

class _Sink:
    """Where finished rows go: nowhere, appended to a CSV, or a rewritten HDF5."""

    def __init__(self, path, template: ScanTable, rows: list):
        self.path = None if path is None else Path(path)
        self.template = template
        self.rows = list(rows)
        self.fh = None
        if self.path is None:
            return
        if file_format(self.path) == "csv":
            template.with_rows(self.rows).to_csv(self.path)
            self.fh = open(self.path, "a")
        else:
            template.with_rows(self.rows).to_hdf5(self.path)

    def add(self, row: dict) -> None:
        values = tuple(row[c] for c in self.template.columns)
        self.rows.append(values)
        if self.fh is not None:
            self.fh.write(self.template.csv_line(values))
            self.fh.flush()
        elif self.path is not None:
            self.template.with_rows(self.rows).to_hdf5(self.path)

    def close(self, table: ScanTable | None = None) -> None:
        if self.fh is not None:
            self.fh.close()
            self.fh = None
        if table is not None and self.path is not None:
            table.write(self.path)      # canonical row order, atomically


def _existing(path, template: ScanTable, points, resume: bool, overwrite: bool) -> dict:
    """Rows already in ``path`` (resume), by point index."""
    if path is None:
        if resume:
            raise ValueError("resume=True needs out= (the file to continue)")
        return {}
    path = Path(path)
    file_format(path)
    if not path.exists():
        return {}
    if not resume:
        if overwrite:
            return {}
        raise FileExistsError(f"{path} exists: resume=True (--resume) continues it, "
                              "overwrite=True (--overwrite) replaces it")
    old = ScanTable.read(path)
    for name, a, b in template._meta_pairs(old):
        if name != "grid" and a != b:
            raise ValueError(f"cannot resume {path}: its {name} is {b!r}, this scan's is "
                             f"{a!r}")
    if old.keys != template.keys or old.columns != template.columns:
        raise ValueError(f"cannot resume {path}: it scans {old.keys}, this scan "
                         f"{template.keys}")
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
        done[where[key]] = r
    return done


# ---------------------------------------------------------------- drivers ----

def _reporter(progress):
    if progress is True:
        return ProgressBar()
    if callable(progress):
        return progress
    return None


def _run_serial(points, rows: dict, settings, sink, report):
    total = len(points)
    for p in points:
        if p.index in rows:
            continue
        prev = rows.get(p.previous) if p.previous is not None else None
        rows[p.index] = solve_point(p, prev, points, settings)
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
                rows[i] = solve_point(p, rows.get(p.previous), points, settings)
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
        rows[i] = solve_point(p, rows.get(p.previous), points, settings)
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
         model: str = DEFAULT_MODEL, backend: str = "dense", N: int = 48, N_base: int = 96,
         modes=DEFAULT_MODES, check: bool = True, chain: int = DEFAULT_CHAIN, out=None,
         resume: bool = False, overwrite: bool = False, progress=True,
         comm=None) -> ScanTable:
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
    model, backend, N, N_base, modes, check
        Passed to :func:`stability.threshold` (N, N_base: Chebyshev points of
        the mode and of the base state).
    chain : int
        Longest continuation run along the last key (module docstring): 1
        disables continuation; runs are the unit of MPI work.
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
    progress : bool or callable
        True: a one-line bar on stderr; a callable is called as
        ``progress(done, total, row)`` after each row is written (raising
        KeyboardInterrupt there interrupts the scan cleanly).
    comm : mpi4py communicator, optional
        With size > 1 the continuation runs are shared among the ranks; rank
        0 gathers the rows and writes the file, identical to a serial run
        (modulo ``seconds``).  Every rank returns the full table.

    Returns
    -------
    ScanTable
        One row per point in scan order (see :mod:`stability.scantable`).
        A point whose threshold fails (Newton, an unresolved base state, no
        unstable mode...) is recorded with its ``error`` and empty results;
        bad input raises ValueError before anything is computed.
    """
    settings = _settings(model, backend, N, N_base, modes, check)
    points = grid_points(base, grid, sheet, chain)
    base = Problem() if base is None else base
    items = _grid_values(grid, PROBLEM_KEYS if sheet is None else SHEET_KEYS,
                         "problem" if sheet is None else "sheet")
    template = _template(base, sheet, items, settings, chain)
    size = 1 if comm is None else comm.Get_size()
    root = comm is None or comm.Get_rank() == 0
    done = _on_root(comm, lambda: _existing(out, template, points, resume, overwrite))
    rows = {i: done[i] for i in done}
    sink = _Sink(out if root else None, template,
                 [tuple(rows[i][c] for c in template.columns) for i in sorted(rows)])
    report = _reporter(progress) if root else None
    if isinstance(report, ProgressBar):
        report.start(len(rows), len(points))
    try:
        if size > 1:
            _run_mpi(comm, points, rows, settings, sink, report)
        else:
            _run_serial(points, rows, settings, sink, report)
    finally:
        if isinstance(report, ProgressBar):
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
