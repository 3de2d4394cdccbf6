"""The labelled result table of a parameter scan, stored as CSV or HDF5.

One row per scanned point (see :func:`stability.scans.scan`), one column per
quantity.  Columns and units:

==================  =====================================================
tau, A, nu, x0      dimensionless groups of the point: tau = mu a h / l_g^2
                    (Eq. 32), A = a / l_g, Poisson's ratio, x0 = r_ind / l_g
E, rho, h, a, mu,   (sheet scans only) the scanned SI parameters
r_ind, g            [Pa, kg/m^3, m, m, -, m, m/s^2]
l_g                 (sheet scans) elasto-gravitational length [m] (Eq. 2)
m                   the first unstable mode m* (integer, Eq. 30)
d_w_over_h          wrinkling threshold d_w / h = d_w(m*) / h (Eq. 31)
d_w                 (sheet scans) the threshold in metres
m_continuous        minimiser m_c of d_w(m) over real m (method newton: converged on
                    the neutral curve; sweep: the parabola, see threshold)
R_over_lg           detachment radius R / l_g of the base state at d_w
slip_front_over_lg  r* / l_g, end of the sliding zone at d_w (partial slip);
                    empty when the whole contact region slides
complete_slip       the whole contact region slides at d_w
d_star_over_h       d* / h, where r* reaches a (0: slides from the start; empty:
                    the sheet lifts off first)
d_w_m{m}            d_w(m) / h of every scanned mode m (method newton without
                    Settings.table computes the integers around m_c only)
modes_computed      the modes whose d_w_m{m} was computed, e.g. "6,7,8": an empty
                    d_w_m{m} cell of a mode listed here is a mode proved stable up
                    to stable_to_over_h; of a mode not listed, a mode not computed
stable_to_over_h    the lift d/h up to which the empty cells of the computed
                    modes were proved stable (empty: every computed mode went
                    unstable)
converged           the threshold passed its resolution checks (empty: not
                    checked, the scan ran with check=False)
edge                m* is an end of the searched modes (never converged then)
drift               drift ratio of lambda_min(m*) between N and 3N/2 (empty:
                    not checked)
resolution_change   |d_w(3N/2) - d_w(N)| / d_w(N) (empty: not checked)
continued           the point was started from its neighbour's threshold
error               empty, or why the point failed (then results are empty)
backend, model,     the solver settings of the row
N, N_base
N_base_used         the base state's N at threshold (method newton raises N_base
                    up to Settings.N_base_max where the state needs it)
seconds             wall time of the point [s]; the only run-dependent column
==================  =====================================================

Missing values are never written as NaN.  A missing value means, in a
``d_w_m{m}`` column, that mode m is stable up to ``stable_to_over_h`` if it
is in ``modes_computed``, and that it was not computed otherwise;
in ``converged``, ``drift`` and ``resolution_change``, that the check was not
run; in a result column of a failed point (``error`` not empty), that nothing
was computed.  In CSV a missing value is an empty cell.  In HDF5 every numeric
column ``/table/<name>`` holds the fill value ``FILL`` (-1, attribute
``fill_value``) there (a boolean column: False) and ``/mask/<name>`` is True;
in addition the boolean
dataset ``/stable`` [row, mode] (modes in ``/modes``) is True exactly where
a mode was proved stable up to ``stable_to_over_h`` (False where it went
unstable, failed or was not computed), and ``/grid/<key>`` holds the
scanned values.
Both formats carry the same JSON metadata (CSV: the ``# meta:`` comment
line; HDF5: the root attribute ``meta``) with the grid, the fixed parameters,
the solver :class:`~stability.settings.Settings` and the toolkit version
(infinity as "inf", :mod:`harness.jsonable`); nothing in them depends on the
time or the machine except the ``seconds`` column (:data:`TIMING_COLUMNS`),
which :meth:`ScanTable.same_as` ignores.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from harness import store
from harness.files import atomic_write
from harness.jsonable import jsonable, unjson_float
from ..settings import Settings, SettingsView

__all__ = ["ScanTable", "TIMING_COLUMNS", "FILL", "FORMAT", "FORMAT_VERSION", "file_format"]

FORMAT = "sheet-stability scan"
FORMAT_VERSION = 3          # 3: modes_computed, stable_to_over_h (not computed != stable)
#: columns that legitimately differ between two runs of the same scan
TIMING_COLUMNS = ("seconds",)
#: the HDF5 fill value of a missing numeric entry (all stored quantities are >= 0)
FILL = -1
TYPES = ("float", "int", "bool", "str")
_HDF5_SUFFIXES = (".h5", ".hdf5", ".hdf")


def file_format(path) -> str:
    """'csv' or 'hdf5' from the file name (.csv, .h5 / .hdf5 / .hdf)."""
    suffix = Path(path).suffix.lower()
    if suffix == ".csv":
        return "csv"
    if suffix in _HDF5_SUFFIXES:
        return "hdf5"
    raise ValueError(f"output file {str(path)!r}: name it *.csv or *.h5 (HDF5)")


# --------------------------------------------------------------- values ----

def _cell(value, kind: str) -> str:
    """One CSV cell: repr of floats (exact round trip), '' for missing."""
    if value is None:
        return ""
    if kind == "float":
        return repr(float(value))
    if kind == "int":
        return str(int(value))
    if kind == "bool":
        return "True" if value else "False"
    return str(value)


def _parse_cell(text: str, kind: str, name: str):
    if kind == "str":
        return text
    if text == "":
        return None
    try:
        if kind == "float":
            return float(text)
        if kind == "int":
            return int(text)
    except ValueError:
        raise ValueError(f"column {name!r}: {text!r} is not a {kind}") from None
    if text not in ("True", "False"):
        raise ValueError(f"column {name!r}: {text!r} is not True / False")
    return text == "True"


# ---------------------------------------------------------------- table ----

@dataclass(frozen=True)
class ScanTable(SettingsView):
    """Labelled scan results (one row per point) and the scan's metadata.

    Attributes
    ----------
    columns : tuple of str     column names (see the module docstring)
    types : tuple of str       per column 'float', 'int', 'bool' or 'str'
    rows : tuple of tuple      values; None marks a missing float / int
    grid : tuple of (key, values)   the scanned parameters in scan order
        (the last one varies fastest)
    fixed : tuple of (name, value)  the parameters held fixed
    kind : 'problem' (dimensionless grid) or 'sheet' (SI grid)
    settings : Settings        how every threshold was computed
    chain : int                longest continuation run (see :func:`scan`)
    version : str              toolkit version that started the scan
    lines : tuple of int       the file line of each row (a table read from CSV;
                               empty otherwise), for messages
    """

    columns: tuple
    types: tuple
    rows: tuple
    grid: tuple
    fixed: tuple
    kind: str
    settings: Settings
    chain: int
    version: str
    lines: tuple = field(default=(), compare=False, repr=False)

    @property
    def modes(self) -> tuple:
        """The modes of the ``d_w_m{m}`` columns (``settings.modes``)."""
        return self.settings.modes

    def __post_init__(self):
        if len(self.columns) != len(self.types):
            raise ValueError("ScanTable: columns and types differ in length")
        bad = [t for t in self.types if t not in TYPES]
        if bad:
            raise ValueError(f"ScanTable: unknown column types {bad}")
        for i, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise ValueError(f"ScanTable row {i}: {len(row)} values for "
                                 f"{len(self.columns)} columns")
            for v, t in zip(row, self.types):
                if t == "float" and v is not None and math.isnan(v):
                    raise ValueError(f"ScanTable row {i}: NaN (use None for missing)")

    # -- access -----------------------------------------------------------

    def __len__(self) -> int:
        return len(self.rows)

    @property
    def keys(self) -> tuple:
        """The scanned parameters (the identity of a point)."""
        return tuple(k for k, _ in self.grid)

    def index(self, name: str) -> int:
        try:
            return self.columns.index(name)
        except ValueError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def row(self, i: int) -> dict:
        return dict(zip(self.columns, self.rows[i]))

    def records(self) -> list:
        """The rows as a list of dicts."""
        return [dict(zip(self.columns, r)) for r in self.rows]

    def key_of(self, row) -> tuple:
        """The scanned-parameter values of a row (a tuple or a dict)."""
        if isinstance(row, dict):
            return tuple(float(row[k]) for k in self.keys)
        return tuple(float(row[self.index(k)]) for k in self.keys)

    def column(self, name: str, masked: bool = False) -> np.ndarray:
        """One column as a NumPy array.

        Float columns are float64 with NaN where a value is missing (a stable
        mode or a failed point); an int column with missing values becomes
        float64 with NaN too.  ``masked=True`` returns a numpy.ma array of the
        column's own type instead.  Bool columns are bool, or object (True,
        False, None) where a value is missing (a check not run); str columns
        object.
        """
        j = self.index(name)
        kind = self.types[j]
        vals = [r[j] for r in self.rows]
        missing = np.array([v is None for v in vals], dtype=bool)
        if kind == "str" or (kind == "bool" and not masked):
            return np.array(vals, dtype=object if kind == "str" or missing.any() else bool)
        dtype = {"float": np.float64, "int": np.int64, "bool": bool}[kind]
        if masked:
            fill = False if kind == "bool" else FILL
            data = np.array([fill if v is None else v for v in vals], dtype=dtype)
            return np.ma.MaskedArray(data, mask=missing)
        if kind == "int" and not missing.any():
            return np.array(vals, dtype=np.int64)
        return np.array([np.nan if v is None else v for v in vals], dtype=np.float64)

    def computed(self) -> np.ndarray:
        """bool [row, mode]: mode ``modes[k]`` was computed at that point."""
        listed = [set() if not text else {int(v) for v in text.split(",")}
                  for text in self.column("modes_computed")]
        return np.array([[m in got for m in self.modes] for got in listed], dtype=bool) \
            .reshape(len(self), len(self.modes))

    def stable(self) -> np.ndarray:
        """bool [row, mode]: mode ``modes[k]`` was proved stable up to the
        row's ``stable_to_over_h`` (not: unstable, failed, or not computed)."""
        err = self.column("error")
        out = self.computed() & (err == "")[:, None]
        for k, m in enumerate(self.modes):
            out[:, k] &= np.ma.getmaskarray(self.column(f"d_w_m{m}", masked=True))
        return out

    # -- comparison -------------------------------------------------------

    def differences(self, other: "ScanTable", ignore=TIMING_COLUMNS) -> list:
        """What differs from ``other`` (metadata, columns, values), ignoring
        the timing columns; floats must agree exactly (bit for bit)."""
        out = [f"{name}: {a!r} != {b!r}" for name, a, b in self._meta_pairs(other) if a != b]
        if self.columns != other.columns:
            return out + [f"columns {self.columns} != {other.columns}"]
        if len(self) != len(other):
            return out + [f"{len(self)} rows != {len(other)} rows"]
        keep = [j for j, c in enumerate(self.columns) if c not in ignore]
        for i, (a, b) in enumerate(zip(self.rows, other.rows)):
            for j in keep:
                if a[j] != b[j]:
                    out.append(f"row {i} column {self.columns[j]}: {a[j]!r} != {b[j]!r}")
        return out

    def same_as(self, other: "ScanTable", ignore=TIMING_COLUMNS) -> bool:
        """Equal metadata and values, except the columns in ``ignore``."""
        return not self.differences(other, ignore)

    def _meta_pairs(self, other):
        """(name, mine, theirs) of the metadata, the most telling first."""
        for name in ("kind", "chain"):
            yield name, getattr(self, name), getattr(other, name)
        mine, theirs = self.settings.to_dict(), other.settings.to_dict()
        for name in mine:
            yield name, mine[name], theirs[name]
        for name in ("grid", "fixed", "types", "version"):
            yield name, getattr(self, name), getattr(other, name)

    def with_rows(self, rows, lines=()) -> "ScanTable":
        return replace(self, rows=tuple(tuple(r) for r in rows), lines=tuple(lines))

    def where(self, i: int) -> str:
        """Where row i is, for a message: 'line L' of its CSV file, else 'row i'."""
        return f"line {self.lines[i]}" if self.lines else f"row {i + 1}"

    # -- metadata ---------------------------------------------------------

    @property
    def description(self) -> str:
        """A timestamp-free, human-readable account of the scan."""
        scanned = "; ".join(f"{k} = {_span(v)}" for k, v in self.grid) or "a single point"
        fixed = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                          for k, v in self.fixed)
        modes = _span_int(self.modes)
        return (f"Wrinkling thresholds of a heavy sheet lifted from a frictional plane "
                f"(m*, d_w/h and d_w(m)/h per mode; docs/derivation.md sec. 4, paper Eqs. "
                f"30-35). Scanned ({self.kind}): {scanned}. Fixed: {fixed}. Model "
                f"{self.model}, backend {self.backend}, N = {self.N}, N_base = {self.N_base}, "
                f"modes {modes}, resolution check {'on' if self.settings.check else 'off'}, "
                f"continuation runs of <= {self.chain} points. sheet-stability "
                f"{self.version}. Missing value: mode stable in range (d_w_m*) or "
                f"failed point (see column error); never NaN.")

    def meta(self) -> dict:
        """The JSON-able metadata shared by the CSV and HDF5 files."""
        return jsonable(dict(format=FORMAT, format_version=FORMAT_VERSION, kind=self.kind,
                             grid=[[k, [float(x) for x in v]] for k, v in self.grid],
                             fixed=[[k, v] for k, v in self.fixed],
                             settings=self.settings.to_dict(), chain=self.chain,
                             toolkit_version=self.version, columns=list(self.columns),
                             types=list(self.types), description=self.description))

    @classmethod
    def empty(cls, meta: dict) -> "ScanTable":
        """A table without rows from :meth:`meta` output (checks the format)."""
        if meta.get("format") != FORMAT:
            raise ValueError(f"not a {FORMAT} file (format {meta.get('format')!r})")
        if meta.get("format_version") != FORMAT_VERSION:
            raise ValueError(f"scan file format {meta.get('format_version')} is not "
                             f"{FORMAT_VERSION}: written by another toolkit version")
        return cls(columns=tuple(meta["columns"]), types=tuple(meta["types"]), rows=(),
                   grid=tuple((k, tuple(float(unjson_float(x)) for x in v))
                              for k, v in meta["grid"]),
                   fixed=tuple((k, unjson_float(v)) for k, v in meta["fixed"]),
                   kind=meta["kind"], settings=Settings.from_dict(meta["settings"]),
                   chain=int(meta["chain"]), version=meta["toolkit_version"])

    # -- CSV --------------------------------------------------------------

    def csv_header(self) -> str:
        """The comment lines and the header line of the CSV file."""
        buf = io.StringIO()
        buf.write(f"# {FORMAT} (format {FORMAT_VERSION}): {self.description}\n")
        buf.write("# units: tau, A = a/l_g, nu, x0 = r_ind/l_g, d_w_over_h and d_w_m<m> = "
                  "d_w/h dimensionless; SI columns in SI units; seconds = wall time\n")
        buf.write("# meta: " + json.dumps(self.meta(), sort_keys=True) + "\n")
        csv.writer(buf, lineterminator="\n").writerow(self.columns)
        return buf.getvalue()

    def csv_line(self, row) -> str:
        """One data line (a tuple in column order or a dict)."""
        if isinstance(row, dict):
            row = tuple(row[c] for c in self.columns)
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(
            [_cell(v, t) for v, t in zip(row, self.types)])
        return buf.getvalue()

    def to_csv(self, path) -> None:
        """Write the table as CSV (atomically: temp file + os.replace)."""
        text = self.csv_header() + "".join(self.csv_line(r) for r in self.rows)
        atomic_write(Path(path), lambda p: p.write_text(text))

    @classmethod
    def _read_csv(cls, path, strict: bool = False) -> "ScanTable":
        lines = Path(path).read_text().split("\n")
        partial = bool(lines) and lines[-1] != ""   # an interrupted, partly written last line
        if lines and lines[-1] == "":
            lines = lines[:-1]
        meta, body = None, []                # body: (file line number, text)
        for number, line in enumerate(lines, start=1):
            if not body and line.startswith("#"):
                if line.startswith("# meta: "):
                    meta = json.loads(line[len("# meta: "):])
                continue
            if line:
                body.append((number, line))
        if meta is None:
            raise ValueError(f"{path}: no '# meta:' line; not a {FORMAT} CSV file")
        table = cls.empty(meta)
        records = list(csv.reader([text for _, text in body]))
        if not records or tuple(records[0]) != table.columns:
            raise ValueError(f"{path}: the header line does not match the metadata")
        rows, numbers = [], []
        for k, rec in enumerate(records[1:]):
            number = body[k + 1][0]
            last = k == len(records) - 2
            if len(rec) != len(table.columns) or (last and partial):
                if last and not strict:
                    break                # truncated last record: resume completes it
                raise ValueError(f"{path}: line {number} has {len(rec)} of "
                                 f"{len(table.columns)} fields" + (
                                     " (cut short: an interrupted scan? --resume completes "
                                     "it)" if last else ""))
            try:
                rows.append(tuple(_parse_cell(v, t, c) for v, t, c
                                  in zip(rec, table.types, table.columns)))
            except ValueError as exc:
                raise ValueError(f"{path}: line {number}: {exc}") from None
            numbers.append(number)
        return table.with_rows(rows, numbers)

    # -- HDF5 -------------------------------------------------------------

    def to_hdf5(self, path) -> None:
        """Write the table as HDF5 (atomically: temp file + os.replace).

        Layout: root attributes ``meta`` (JSON), ``description``,
        ``toolkit_version``, ``model``, ``backend``, ``N``, ``N_base``,
        ``kind``, ``grid_keys``; ``/grid/<key>``, ``/modes``,
        ``/table/<column>`` (attribute ``type``; numeric ones also
        ``fill_value``), ``/mask/<column>`` for numeric columns (True =
        missing) and ``/stable`` [row, mode].
        """
        store.write(Path(path), self._fill_h5)

    def _fill_h5(self, f) -> None:
        h5py = store.h5py()
        store.set_json(f.attrs, "meta", self.meta())
        f.attrs["description"] = self.description
        f.attrs["toolkit_version"] = self.version
        for name in ("model", "backend", "kind"):
            f.attrs[name] = getattr(self, name)
        f.attrs["N"], f.attrs["N_base"] = self.N, self.N_base
        f.attrs["grid_keys"] = ",".join(self.keys)
        g = f.create_group("grid")
        for k, v in self.grid:
            g.create_dataset(k, data=np.array(v, dtype=np.float64))
        f.create_dataset("modes", data=np.array(self.modes, dtype=np.int64))
        t, m = f.create_group("table", track_order=True), f.create_group("mask")
        for j, (name, kind) in enumerate(zip(self.columns, self.types)):
            vals = [r[j] for r in self.rows]
            if kind == "str":
                ds = t.create_dataset(name, data=np.array(vals, dtype=object),
                                      dtype=h5py.string_dtype("utf-8"))
            else:
                col = self.column(name, masked=True)
                fill = False if kind == "bool" else FILL
                ds = t.create_dataset(name, data=col.filled(fill))
                ds.attrs["fill_value"] = fill
                m.create_dataset(name, data=np.ma.getmaskarray(col))
            ds.attrs["type"] = kind
        st = f.create_dataset("stable", data=self.stable())
        st.attrs["description"] = ("True where mode /modes[k] was proved stable up to "
                                   "stable_to_over_h (its d_w_m<m> is missing and it is "
                                   "in modes_computed)")

    @classmethod
    def _read_h5(cls, path) -> "ScanTable":
        with store.opened(path, f"a {FORMAT} file") as f:
            table = cls.empty(store.get_json(f.attrs, "meta"))
            cols = []
            for name, kind in zip(table.columns, table.types):
                ds = f["table"][name]
                if kind == "str":
                    cols.append([str(s) for s in ds.asstr()[()]])
                else:
                    miss = f["mask"][name][()]
                    cast = {"float": float, "int": int, "bool": bool}[kind]
                    cols.append([None if mk else cast(v) for v, mk in zip(ds[()], miss)])
        return table.with_rows(zip(*cols) if cols and cols[0] else [])

    # -- any format -------------------------------------------------------

    def write(self, path) -> None:
        """CSV or HDF5 by the file name."""
        (self.to_csv if file_format(path) == "csv" else self.to_hdf5)(path)

    @classmethod
    def read(cls, path, strict: bool = False) -> "ScanTable":
        """Read a table written by :meth:`to_csv` or :meth:`to_hdf5`.

        A partial file left by an interrupted scan is read up to its last
        complete row; with ``strict`` a cut-short last line is refused (for
        analyses such as :func:`stability.fit.fit`).  Anything that is not a
        scan file raises ValueError naming the file.
        """
        path = Path(path)
        with open(path, "rb") as fh:
            is_h5 = fh.read(8) == store.SIGNATURE
        try:
            return cls._read_h5(path) if is_h5 else cls._read_csv(path, strict)
        except ValueError as exc:
            if str(path) in str(exc):
                raise
            raise ValueError(f"{path}: not a readable {FORMAT} file ({exc})") from None
        except (OSError, KeyError, TypeError, UnicodeDecodeError) as exc:
            raise ValueError(f"{path}: not a readable {FORMAT} file ({type(exc).__name__}: "
                             f"{exc})") from None


def _span(values) -> str:
    v = list(values)
    if len(v) <= 4:
        return ", ".join(f"{x:g}" for x in v)
    return f"{len(v)} values from {v[0]:g} to {v[-1]:g}"


def _span_int(modes) -> str:
    m = list(modes)
    if len(m) > 2 and m == list(range(m[0], m[-1] + 1)):
        return f"{m[0]}..{m[-1]}"
    return ",".join(str(x) for x in m)
