"""stability.fit: the friction law m = m0 (1 + c tau), d_w/h = (d_w0/h)(1 + c tau)^2."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from basestates import paper
from basestates.paper import K as PAPER_K
from stability import Settings
from stability.fit import fit
from stability.scans import ScanTable

C, M0, D0 = paper.C, float(paper.M0), paper.D_W0_OVER_H


def synthetic(c=C, n=8, noise=0.0, seed=3, tau_hi=1.9):
    rng = np.random.default_rng(seed)
    tau = np.linspace(0.0, tau_hi, n)
    m = M0 * (1 + c * tau)
    d = D0 * (1 + c * tau) ** 2
    if noise:
        m = m + rng.normal(0.0, noise, n) * np.r_[0, np.ones(n - 1)]
        d = d + rng.normal(0.0, 2 * noise, n) * np.r_[0, np.ones(n - 1)]
    return tau, m, d


def test_exact_data_give_c_back_every_way():
    res = fit(synthetic(), tau_max=2.0)
    for f in res.fits:
        assert math.isclose(f.param("c")[0], C, rel_tol=1e-9), (f.observable, f.method)
    assert math.isclose(res.c, C, rel_tol=1e-9)
    assert res.m0 == M0 and res.d_w0_over_h == D0
    assert math.isclose(res.scaling[0].values[0], D0 / M0 ** 2, rel_tol=1e-9)   # exact: d ~ m^2


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_noisy_data_interval_contains_c(seed):
    tau, m, d = synthetic(noise=0.02, seed=seed)
    res = fit({"tau": tau, "m": m, "d_w_over_h": d, "m_continuous": m})
    assert res.c_low < C < res.c_high
    assert res.c_high - res.c_low < 0.02
    for f in res.fits:
        c, lo, hi = f.param("c")
        assert lo < C < hi, (f.observable, f.method, lo, hi)
    free = res.get("m", "free")
    m0, lo, hi = free.param("m0")
    assert lo < M0 < hi and free.dof == len(tau) - 2
    assert res.get("m", "paper").dof == len(tau) - 2   # tau = 0 left out, one parameter
    k, klo, khi = res.scaling[0].param("k")
    assert klo < D0 / M0 ** 2 < khi and abs(k - PAPER_K) < 0.01


def test_tau_max_and_missing_values_select_points():
    tau, m, d = synthetic(n=12, tau_hi=4.0)
    d = d.copy()
    d[3] = np.nan                       # a failed point
    res = fit((tau, m, d), tau_max=2.0)
    assert max(res.tau) < 2.0 and tau[3] not in res.tau
    assert res.m0_continuous is None and len(res.fits) == 4


def test_reference_can_be_given_without_a_tau_zero_row():
    tau, m, d = synthetic()
    res = fit((tau[1:], m[1:], d[1:]), m0=M0, d_w0=D0)
    assert math.isclose(res.c, C, rel_tol=1e-9) and res.reference == "given"
    with pytest.raises(ValueError, match="tau = 0"):
        fit((tau[1:], m[1:], d[1:]))


@pytest.mark.parametrize("n", [1, 2])
def test_too_few_points_is_a_clear_error(n):
    tau, m, d = synthetic(n=8)
    with pytest.raises(ValueError, match="at least 3 points"):
        fit((tau[:n], m[:n], d[:n]))
    with pytest.raises(ValueError, match="tau < 0.3"):
        fit((tau, m, d), tau_max=0.3)


def test_several_tau_zero_rows_are_ambiguous():
    tau, m, d = synthetic()
    with pytest.raises(ValueError, match="rows at tau = 0"):
        fit((np.r_[0.0, tau], np.r_[7.0, m], np.r_[16.0, d]))


def _table(tau, m, d, mc):
    cols = ("tau", "m", "d_w_over_h", "m_continuous", "converged", "error")
    types = ("float", "int", "float", "float", "bool", "str")
    rows = [(float(t), int(a), float(b), float(c), True, "") for t, a, b, c in zip(tau, m, d, mc)]
    # a failed point with finite (bogus) values: only its error marks it as failed
    rows.append((1.0, 99, 1e3, 99.0, False, "NewtonError: failed"))
    return ScanTable(columns=cols, types=types, rows=tuple(rows), grid=(("tau", tuple(tau)),),
                     fixed=(), kind="problem",
                     settings=Settings(N=32, N_base=64, modes=(7, 8)), chain=4,
                     version="0.1.0")


def test_table_and_cli_json(tmp_path, capsys):
    tau, mc, d = synthetic(n=7)
    m = np.round(mc)                    # the integer count, a staircase
    table = _table(tau, m, d, mc)
    res = fit(table)
    assert res.get("m_continuous", "paper").param("c")[0] == pytest.approx(C, rel=1e-9)
    assert res.get("m", "paper").param("c")[0] != pytest.approx(C, rel=1e-3)
    path = tmp_path / "t.csv"
    table.to_csv(path)
    from stability.cli import main
    assert main(["fit", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("c", "c_low", "c_high", "m0", "d_w0_over_h", "method"):
        assert key in out
    assert out["c"] == pytest.approx(res.c, rel=1e-12) and out["m0"] == 7
    assert out["c_low"] == pytest.approx(res.c_low, rel=1e-12) and out["n"] == len(res.tau)
    assert main(["fit", str(path)]) == 0
    text = capsys.readouterr().out
    assert "m_continuous" in text and "Eq. 33" in text and "95 %" in text


def test_cli_fit_errors(tmp_path, capsys):
    from stability.cli import main
    with pytest.raises(SystemExit):
        main(["fit", str(tmp_path / "missing.csv")])
    assert "no such file" in capsys.readouterr().err
    tau, m, d = synthetic(n=2)
    path = tmp_path / "t.csv"
    _table(tau, m, d, m).to_csv(path)
    with pytest.raises(SystemExit):
        main(["fit", str(path)])
    assert "at least 3 points" in capsys.readouterr().err
