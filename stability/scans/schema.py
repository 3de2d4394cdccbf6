"""The columns of a scan table and the row of one point (docs in :mod:`.table`)."""
from __future__ import annotations

from dataclasses import fields

import numpy as np

import basestates as bs
from ..settings import Settings
from .grid import PROBLEM_KEYS, Point
from .table import ScanTable

__all__ = ["columns", "template", "row"]


def columns(kind: str, keys: tuple, modes: tuple) -> tuple:
    """(names, types) of the table of a ``kind`` scan over ``keys``."""
    params = list(keys)
    extra = PROBLEM_KEYS + (("l_g",) if kind == "sheet" else ())
    params += [k for k in extra if k not in params]
    cols = [(p, "float") for p in params]
    cols += [("m", "int"), ("d_w_over_h", "float")]
    if kind == "sheet":
        cols.append(("d_w", "float"))
    cols += [("m_continuous", "float"), ("R_over_lg", "float"), ("slip_front_over_lg", "float"),
             ("complete_slip", "bool"), ("d_star_over_h", "float")]
    cols += [(f"d_w_m{m}", "float") for m in modes]
    cols += [("modes_computed", "str"), ("stable_to_over_h", "float")]
    cols += [("converged", "bool"), ("edge", "bool"), ("drift", "float"),
             ("resolution_change", "float"),
             ("continued", "bool"), ("error", "str"), ("backend", "str"), ("model", "str"),
             ("N", "int"), ("N_base", "int"), ("N_base_used", "int"), ("seconds", "float")]
    return tuple(c for c, _ in cols), tuple(t for _, t in cols)


def template(base, sheet, items: tuple, settings: Settings, chain: int) -> ScanTable:
    """The empty table of a scan: columns, grid, fixed parameters, settings."""
    kind = "problem" if sheet is None else "sheet"
    keys = tuple(k for k, _ in items)
    names, types = columns(kind, keys, settings.modes)
    src = base if sheet is None else sheet
    fixed = [(f.name, getattr(src, f.name)) for f in fields(src) if f.name not in keys]
    if sheet is not None:
        fixed += [("outer", base.outer), ("gravity", base.gravity), ("slip", base.slip)]
    fixed = tuple((k, float(v) if isinstance(v, (int, float)) else v) for k, v in fixed)
    return ScanTable(columns=names, types=types, rows=(), grid=items, fixed=fixed, kind=kind,
                     settings=settings, chain=int(chain), version=bs.__version__)


def row(point: Point, res, continued: bool, error: str, settings: Settings,
        seconds: float) -> dict:
    """The row of one point from its ThresholdResult (None if it failed)."""
    p = point.problem
    out = dict(point.values)
    out.update(tau=p.tau, A=p.A, nu=p.nu, x0=p.x0)
    if point.sheet is not None:
        out.update((k, getattr(point.sheet, k)) for k, _ in point.values)
        out["l_g"] = point.sheet.l_g
    ok = res is not None
    per_mode = {t.m: t.d_w_over_h for t in res.modes} if ok else {}
    out.update(m=res.m if ok else None, d_w_over_h=res.d_w_over_h if ok else None,
               m_continuous=res.m_continuous if ok else None,
               R_over_lg=res.base_state.X if ok else None,
               slip_front_over_lg=res.base_state.slip_front_over_lg if ok else None,
               complete_slip=res.base_state.complete_slip if ok else None,
               d_star_over_h=res.d_star_over_h if ok else None,
               converged=res.converged if ok else False,
               edge=res.edge if ok else False,
               drift=res.drift if ok else None,
               resolution_change=res.resolution_change if ok else None,
               continued=continued, error=error, backend=settings.backend,
               model=settings.model, N=settings.N, N_base=settings.N_base,
               N_base_used=res.base_state.N if ok else None,
               seconds=float(seconds))
    if point.sheet is not None:
        out["d_w"] = res.d_w_over_h * point.sheet.h if ok else None
    for m in settings.modes:
        out[f"d_w_m{m}"] = per_mode.get(m)
    computed = sorted(per_mode) if ok else []
    out["modes_computed"] = ",".join(map(str, computed))
    bounds = [t.stable_to for t in res.modes if t.stable_to is not None] if ok else []
    out["stable_to_over_h"] = min(bounds) if bounds else None
    return {k: (float(v) if isinstance(v, (float, np.floating)) else v)
            for k, v in out.items()}
