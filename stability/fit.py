"""The friction law of the wrinkling threshold fitted to a tau scan.

The paper (Sec. VI B) expects, to first order in tau = mu a h / l_g^2 (Eq. 32),

    m      = m0 (1 + c tau)                   (Eq. 34)
    d_w/h  = (d_w0/h) (1 + c tau)^2           (Eq. 35)
    d_w/h  = k m^2,   k ~ 0.33                (Eq. 33)

and fits c ~ 0.14 for tau < 2 from the finite-element wrinkle counts, with m0
and d_w0 fixed to the frictionless values.  :func:`fit` does that ("the
paper's way": m0, d_w0 fixed, one free c) and the fit with everything free,
for the integer m (what the paper's FES counted), for the continuous minimiser
m_continuous and for d_w/h, and fits k of Eq. 33.

Fits are scipy.optimize.curve_fit (Levenberg-Marquardt); intervals are 95 %
confidence intervals from its covariance s^2 (J^T J)^-1 (s^2 the residual
variance, ``absolute_sigma=False``) and Student's t with n - p degrees of
freedom.  The paper's way leaves out the tau = 0 rows: there the law is m0
whatever c, so they carry no information on c.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warnings

from scipy import stats
from scipy.optimize import OptimizeWarning, curve_fit

from basestates import paper

__all__ = ["fit", "FitResult", "CurveFit"]

LEVEL = 0.95


@dataclass(frozen=True)
class CurveFit:
    """One least-squares fit.

    Attributes
    ----------
    observable : 'm', 'm_continuous' or 'd_w_over_h'
    equation : the paper's equation ('Eq. 34', 'Eq. 35', 'Eq. 33')
    method : 'paper' (prefactor fixed) or 'free'
    names, values, low, high : the free parameters and their 95 % intervals
    fixed : tuple of (name, value), the parameters held fixed
    x, y : the data fitted (x = tau, or m for Eq. 33)
    residuals : y - model, per point
    dof : degrees of freedom n - p
    """

    observable: str
    equation: str
    method: str
    names: tuple
    values: tuple
    low: tuple
    high: tuple
    fixed: tuple
    x: tuple
    y: tuple
    residuals: tuple
    dof: int

    def param(self, name: str) -> tuple:
        """(value, low, high) of a free parameter, or (value, value, value)
        of a fixed one."""
        if name in self.names:
            i = self.names.index(name)
            return self.values[i], self.low[i], self.high[i]
        v = dict(self.fixed)[name]
        return v, v, v

    @property
    def rms(self) -> float:
        return float(np.sqrt(np.mean(np.square(self.residuals))))

    def to_dict(self) -> dict:
        out = dict(observable=self.observable, equation=self.equation, method=self.method,
                   n=len(self.x), dof=self.dof, rms=self.rms,
                   residuals=list(self.residuals))
        for n, v, lo, hi in zip(self.names, self.values, self.low, self.high):
            out.update({n: v, f"{n}_low": lo, f"{n}_high": hi})
        out.update(dict(self.fixed))
        out["fixed"] = [n for n, _ in self.fixed]
        return out


@dataclass(frozen=True)
class FitResult:
    """The friction fits of one scan.

    Attributes
    ----------
    tau_max : float        points with tau < tau_max were used
    tau : tuple            their tau
    m0, m0_continuous, d_w0_over_h : the frictionless references of the
                           paper's way (from the tau = 0 row or given)
    reference : str        where they came from
    fits : tuple of CurveFit   (m, m_continuous, d_w_over_h) x (paper, free)
    scaling : tuple of CurveFit  d_w/h = k m^2 with m and m_continuous
    unconverged : int      rows used whose threshold failed its resolution check
    c, c_low, c_high, method : the headline: the paper's way on the integer m
    """

    tau_max: float
    tau: tuple
    m0: float
    m0_continuous: float | None
    d_w0_over_h: float
    reference: str
    fits: tuple
    scaling: tuple
    unconverged: int = 0

    def get(self, observable: str, method: str) -> CurveFit | None:
        for f in self.fits:
            if f.observable == observable and f.method == method:
                return f
        return None

    @property
    def headline(self) -> CurveFit:
        return self.get("m", "paper")

    @property
    def c(self) -> float:
        return self.headline.param("c")[0]

    @property
    def c_low(self) -> float:
        return self.headline.param("c")[1]

    @property
    def c_high(self) -> float:
        return self.headline.param("c")[2]

    @property
    def method(self) -> str:
        return "paper: m = m0 (1 + c tau), m0 fixed (Eq. 34), integer m"

    def to_dict(self) -> dict:
        k = self.scaling[0]
        return dict(c=self.c, c_low=self.c_low, c_high=self.c_high, m0=self.m0,
                    m0_continuous=self.m0_continuous, d_w0_over_h=self.d_w0_over_h,
                    method=self.method, level=LEVEL, tau_max=self.tau_max, n=len(self.tau),
                    tau=list(self.tau), reference=self.reference,
                    k=k.values[0], k_low=k.low[0], k_high=k.high[0],
                    paper_c=paper.C, paper_k=paper.K, unconverged=self.unconverged,
                    fits=[f.to_dict() for f in self.fits],
                    scaling=[f.to_dict() for f in self.scaling])

    def report(self) -> str:
        """A plain-text summary: the headline c and the fits side by side."""
        tau = self.tau
        lines = [f"friction fit over {len(tau)} points with tau < {self.tau_max:g} "
                 f"(tau = {min(tau):g} .. {max(tau):g}); 95 % intervals (Student t)",
                 f"  frictionless reference ({self.reference}): m0 = {self.m0:g}"
                 + ("" if self.m0_continuous is None else
                    f" (continuous {self.m0_continuous:.4g})")
                 + f", d_w0/h = {self.d_w0_over_h:.5g}",
                 f"  c = {self.c:.4f}  [{self.c_low:.4f}, {self.c_high:.4f}]   "
                 f"(method {self.method}); the paper fits c ~ {paper.C}", "",
                 f"  {'observable':<14} {'law':<34} {'method':<7} {'c':<8} "
                 f"{'95 % interval':<19} {'prefactor [95 %]':<29} rms"]
        laws = {"m": "m = m0 (1 + c tau)", "m_continuous": "m = m0 (1 + c tau)",
                "d_w_over_h": "d_w/h = d0 (1 + c tau)^2"}
        for f in self.fits:
            c, lo, hi = f.param("c")
            pre = "m0" if f.observable != "d_w_over_h" else "d_w0_over_h"
            pv, pl, ph = f.param(pre)
            ptxt = (f"{pv:.5g} (fixed)" if pre not in f.names
                    else f"{pv:.5g} [{pl:.5g}, {ph:.5g}]")
            lines.append(f"  {f.observable:<14} {laws[f.observable] + ', ' + f.equation:<34} "
                         f"{f.method:<7} {c:<8.4f} {f'[{lo:.4f}, {hi:.4f}]':<19} {ptxt:<29} "
                         f"{f.rms:.3g}")
        lines.append("")
        if self.m0_continuous is not None:
            lines.append("  (m is the integer first unstable mode, as the paper's FES count "
                         "wrinkles; m_continuous the real minimiser of d_w(m))")
        for f in self.scaling:
            k, lo, hi = f.param("k")
            lines.append(f"  d_w/h = k m^2 (Eq. 33) with {f.observable:<13}: k = {k:.4f} "
                         f"[{lo:.4f}, {hi:.4f}]  rms {f.rms:.3g}   (paper: {paper.K})")
        flat = [f"{f.observable} ({f.method})" for f in self.fits if f.rms == 0.0]
        if flat:
            lines.append(f"  note: {', '.join(flat)} fit exactly (e.g. the integer m does not "
                         "change over the range): their interval has no spread; use "
                         "m_continuous or a wider tau range")
        if self.unconverged:
            lines.append(f"  warning: {self.unconverged} of the points did not pass the "
                         "resolution check (column converged)")
        return "\n".join(lines)


# ------------------------------------------------------------------ data ----

def _rows(source, where):
    """The table's usable rows: not failed, and matching ``where``; with a
    description of each row for messages (its file line, or its index)."""
    ok = source.column("error") == ""
    for key, value in (where or {}).items():
        if key not in source.columns:
            raise ValueError(f"fit: where {key!r}: the table has no column {key!r} "
                             f"(scanned: {', '.join(source.keys)})")
        col = source.column(key)
        match = np.isclose(col, float(value), rtol=1e-12, atol=0) | (col == float(value))
        if not match.any():
            raise ValueError(f"fit: where {key} = {value:g} selects no row (values: "
                             f"{', '.join(f'{v:g}' for v in np.unique(col))})")
        ok &= match
    return np.flatnonzero(ok)


def _check_finite(d: dict, labels) -> None:
    """A damaged row (inf, a negative threshold or mode) is refused by its place."""
    for k, low in (("tau", None), ("m", 0.0), ("d_w_over_h", 0.0), ("m_continuous", 0.0)):
        v = d.get(k)
        if v is None:
            continue
        for i in np.flatnonzero(np.isinf(v) | (np.isfinite(v) & (v <= low if low is not None
                                                                  else v < 0))):
            need = "finite and >= 0" if low is None else "finite and > 0"
            raise ValueError(f"fit: {labels[i]}: {k} = {v[i]:g} must be {need} (a damaged "
                             "table? recompute that point)")


def _data(source, where=None) -> dict:
    """tau, m, d_w_over_h, m_continuous (or None), converged as float arrays.
    A scan table is anything with ``column``, ``columns``, ``keys`` and
    ``where`` (:class:`stability.scans.ScanTable`)."""
    if all(hasattr(source, a) for a in ("column", "columns", "keys", "where")):
        idx = _rows(source, where)
        labels = [source.where(i) for i in idx]
        cols = {k: source.column(k) for k in source.keys}
        seen = {}
        for i in idx:
            point = tuple(float(cols[k][i]) for k in source.keys)
            if point in seen:
                at = ", ".join(f"{k} = {v:g}" for k, v in zip(source.keys, point))
                raise ValueError(f"{source.where(seen[point])} and {source.where(i)} are the "
                                 f"same point ({at}): a point fitted twice would weigh "
                                 "double; remove the duplicate")
            seen[point] = i
        d = {k: source.column(k)[idx] for k in ("tau", "m", "d_w_over_h")}
        d["m_continuous"] = (source.column("m_continuous")[idx]
                             if "m_continuous" in source.columns else None)
        d["converged"] = source.column("converged")[idx]
        keys = [k for k in source.keys if k != "tau"]
    else:
        if where:
            raise ValueError("fit: where= selects rows of a ScanTable; select the arrays "
                             "yourself")
        keys = []
        if isinstance(source, dict):
            missing = [k for k in ("tau", "m", "d_w_over_h") if k not in source]
            if missing:
                raise ValueError(f"fit: the data need {', '.join(missing)}")
            d = {k: source[k] for k in ("tau", "m", "d_w_over_h")}
            d["m_continuous"] = source.get("m_continuous")
            d["converged"] = source.get("converged")
        else:
            seq = list(source)
            if len(seq) not in (3, 4):
                raise ValueError("fit: give a ScanTable, a dict or (tau, m, d_w_over_h"
                                 "[, m_continuous])")
            d = dict(tau=seq[0], m=seq[1], d_w_over_h=seq[2],
                     m_continuous=seq[3] if len(seq) == 4 else None, converged=None)
        labels = None
    out = {}
    for k in ("tau", "m", "d_w_over_h", "m_continuous"):
        if d[k] is not None:
            out[k] = np.asarray([np.nan if v is None else v for v in np.ravel(d[k])], float)
    n = out["tau"].size
    if any(v.size != n for v in out.values()):
        raise ValueError("fit: tau, m, d_w_over_h (and m_continuous) differ in length")
    _check_finite(out, labels or [f"point {i + 1}" for i in range(n)])
    out.setdefault("m_continuous", None)
    # False only where the check ran and failed (None: not checked)
    out["converged"] = (np.ones(n, bool) if d["converged"] is None
                        else np.array([v is not False for v in d["converged"]], bool))
    out["keys"] = keys
    return out


def _select(d: dict, tau_max: float) -> dict:
    if not (math.isfinite(tau_max) and tau_max > 0):
        raise ValueError(f"tau_max = {tau_max}: must be a positive number")
    keep = np.isfinite(d["tau"]) & np.isfinite(d["m"]) & np.isfinite(d["d_w_over_h"])
    keep &= d["tau"] < tau_max
    if d["m_continuous"] is not None:
        if not np.isfinite(d["m_continuous"][keep]).all():
            d = dict(d, m_continuous=None)
    out = {k: (v if k == "keys" or v is None else v[keep]) for k, v in d.items()}
    n, taus = out["tau"].size, np.unique(out["tau"])
    positive = int(np.sum(out["tau"] > 0))
    if n < 3 or taus.size < 2 or positive < 2:
        raise ValueError(
            f"fit needs at least 3 points with 0 <= tau < {tau_max:g}, at least 2 of them "
            f"with tau > 0 (got {n} usable points, {positive} with tau > 0; failed or "
            "empty rows are skipped): scan more tau values or raise tau_max")
    if np.any(out["tau"] < 0):
        raise ValueError("fit: tau must be >= 0")
    return out


def _references(d: dict, m0, d_w0) -> tuple:
    """(m0, m0_continuous, d_w0_over_h, where from)."""
    zero = np.flatnonzero(d["tau"] == 0)
    if zero.size > 1:
        others = ", ".join(d["keys"]) or "another parameter"
        how = (f"select one with where={{'{d['keys'][0]}': value}} (command line: --where "
               f"{d['keys'][0]}=VALUE)" if d["keys"] else "select the rows of one series")
        raise ValueError(f"fit: {zero.size} rows at tau = 0: the table varies {others} as "
                         f"well as tau, and the law is fitted to one series at a time: {how}")
    if (m0 is None or d_w0 is None) and zero.size == 0:
        raise ValueError("fit: no tau = 0 row to fix the frictionless m0 and d_w0 (the "
                         "paper's way): include tau = 0 in the scan or give m0 and d_w0")
    for name, v in (("m0", m0), ("d_w0", d_w0)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise ValueError(f"fit: {name} = {v} must be a positive number")
    i = zero[0] if zero.size else None
    mc = d["m_continuous"]
    ref_m0 = float(d["m"][i]) if m0 is None else float(m0)
    ref_mc = (float(mc[i]) if m0 is None else float(m0)) if mc is not None else None
    ref_d = float(d["d_w_over_h"][i]) if d_w0 is None else float(d_w0)
    where = ("the tau = 0 row" if m0 is None and d_w0 is None else
             "given" if m0 is not None and d_w0 is not None else
             "given m0" if m0 is not None else "given d_w0")
    return ref_m0, ref_mc, ref_d, where


# -------------------------------------------------------------- fitting ----

def _least_squares(f, x, y, p0, names, fixed, observable, equation, method) -> CurveFit:
    x, y = np.asarray(x, float), np.asarray(y, float)
    dof = x.size - len(p0)
    if dof < 1:
        raise ValueError(f"fit of {observable} ({method}): {x.size} points for "
                         f"{len(p0)} parameters; need at least {len(p0) + 1}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OptimizeWarning)   # judged below from pcov
        try:
            popt, pcov = curve_fit(f, x, y, p0=np.asarray(p0, float), method="lm",
                                   xtol=1e-14, ftol=1e-14, gtol=1e-14, maxfev=10000)
        except RuntimeError as exc:
            raise ValueError(f"fit of {observable} ({method}) failed: {exc}") from None
    if not np.all(np.isfinite(popt)):
        raise ValueError(f"fit of {observable} ({method}) failed: non-finite parameters")
    exact = np.all(np.abs(y - f(x, *popt)) <= 1e-12 * max(1.0, float(np.abs(y).max())))
    if exact:       # e.g. an integer m that does not change: an interval of no spread
        pcov = np.zeros((len(p0), len(p0)))
    elif not np.all(np.isfinite(pcov)):
        raise ValueError(f"fit of {observable} ({method}): the data do not determine "
                         f"{', '.join(names)} (all tau equal?)")
    se = np.sqrt(np.clip(np.diag(pcov), 0.0, None))
    half = stats.t.ppf(0.5 + LEVEL / 2, dof) * se
    res = y - f(x, *popt)
    return CurveFit(observable=observable, equation=equation, method=method,
                    names=tuple(names), values=tuple(float(v) for v in popt),
                    low=tuple(float(v) for v in popt - half),
                    high=tuple(float(v) for v in popt + half),
                    fixed=tuple((k, float(v)) for k, v in fixed), x=tuple(x.tolist()),
                    y=tuple(y.tolist()), residuals=tuple(float(r) for r in res), dof=dof)


def _fit_m(tau, m, m0, observable) -> tuple:
    """Eq. 34 the paper's way (m0 fixed, tau > 0 only) and free."""
    pos = tau > 0
    fixed = _least_squares(lambda t, c: m0 * (1 + c * t), tau[pos], m[pos], [0.1], ["c"],
                           [("m0", m0)], observable, "Eq. 34", "paper")
    free = _least_squares(lambda t, a, c: a * (1 + c * t), tau, m,
                          [float(np.mean(m)), fixed.values[0]], ["m0", "c"], [],
                          observable, "Eq. 34", "free")
    return fixed, free


def _fit_dw(tau, d, d0) -> tuple:
    """Eq. 35 the paper's way (d_w0 fixed, tau > 0 only) and free."""
    pos = tau > 0
    fixed = _least_squares(lambda t, c: d0 * (1 + c * t) ** 2, tau[pos], d[pos], [0.1],
                           ["c"], [("d_w0_over_h", d0)], "d_w_over_h", "Eq. 35", "paper")
    free = _least_squares(lambda t, a, c: a * (1 + c * t) ** 2, tau, d,
                          [float(np.min(d)), fixed.values[0]], ["d_w0_over_h", "c"], [],
                          "d_w_over_h", "Eq. 35", "free")
    return fixed, free


def _fit_k(m, d, observable) -> CurveFit:
    """Eq. 33: d_w/h = k m^2."""
    return _least_squares(lambda x, k: k * x ** 2, m, d, [paper.K], ["k"], [], observable,
                          "Eq. 33", "free")


def fit(table_or_arrays, m0: float | None = None, d_w0: float | None = None,
        tau_max: float = 2.0, where: dict | None = None) -> FitResult:
    """Fit the paper's friction law (Eqs. 33-35) to a scan over tau.

    Parameters
    ----------
    table_or_arrays : ScanTable, dict or tuple
        A :class:`~stability.scans.ScanTable` with the columns tau, m,
        d_w_over_h, m_continuous (failed rows are skipped), or a dict with
        those keys, or a tuple (tau, m, d_w_over_h[, m_continuous]).
        Missing values (None / NaN) are skipped.
    m0 : float, optional
        Frictionless number of wrinkles of the paper's way (Eq. 34); default
        the tau = 0 row (integer m for the m fit, m_continuous for the
        continuous fit; a given m0 is used for both).
    d_w0 : float, optional
        Frictionless d_w0 / h of the paper's way (Eq. 35); default the tau = 0
        row.
    tau_max : float
        Only points with tau < tau_max are fitted (the paper: tau < 2).
    where : dict, optional
        For a ScanTable that scans more than tau: the rows of one series,
        e.g. ``{'A': 33.5}``.

    Returns
    -------
    FitResult
        ``.c``, ``.c_low``, ``.c_high``: the paper's way on the integer m;
        ``.fits``: both ways for m, m_continuous and d_w/h; ``.scaling``:
        k of Eq. 33; ``.to_dict()``, ``.report()``.

    Raises
    ------
    ValueError
        Fewer than 3 usable points with tau < tau_max (or fewer than 2 with
        tau > 0), no tau = 0 row and no m0 / d_w0, or several tau = 0 rows.
    """
    d = _select(_data(table_or_arrays, where), float(tau_max))
    ref_m, ref_mc, ref_d, where = _references(d, m0, d_w0)
    tau = d["tau"]
    fits = list(_fit_m(tau, d["m"], ref_m, "m"))
    scaling = [_fit_k(d["m"], d["d_w_over_h"], "m")]
    if d["m_continuous"] is not None:
        fits += _fit_m(tau, d["m_continuous"], ref_mc, "m_continuous")
        scaling.append(_fit_k(d["m_continuous"], d["d_w_over_h"], "m_continuous"))
    fits += _fit_dw(tau, d["d_w_over_h"], ref_d)
    return FitResult(tau_max=float(tau_max), tau=tuple(tau.tolist()), m0=ref_m,
                     m0_continuous=ref_mc, d_w0_over_h=ref_d, reference=where,
                     fits=tuple(fits), scaling=tuple(scaling),
                     unconverged=int(np.sum(~d["converged"])))
