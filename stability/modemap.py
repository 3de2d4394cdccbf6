"""The stability map: lambda_min(d/h, m) on a grid of lifts, and its neutral curve.

:func:`mode_curve` computes the map (one continued base state per lift, the
smallest eigenvalue of every mode there); :func:`neutral_curve` reads the
per-mode thresholds d_w(m) off it by linear interpolation.  The exact roots
are :func:`stability.find_threshold`'s; the map is for seeing the whole
(d, m) plane at once (``python -m stability map``, :func:`stability.plot.stability_map`).
"""
from __future__ import annotations

import numpy as np

import basestates as bs
from harness.blas import single_threaded
from . import eigen
from .settings import Settings
from .threshold import lambda_min

__all__ = ["mode_curve", "neutral_curve"]


@single_threaded
def mode_curve(problem, deltas, settings: Settings | None = None, **overrides):
    """lambda_min(delta, m) on a grid: (deltas, states, array [len(deltas), len(modes)]).

    ``deltas`` the increasing lifts d/h (the command line's --d-range); the
    modes and solver are ``settings.modes`` etc. (``overrides`` replace fields).
    """
    s = Settings.make(settings, **overrides)
    eigen.require_backend(s.backend)
    states = bs.branch(problem, deltas, N=s.N_base)
    lam = np.array([[lambda_min(st, m, s) for m in s.modes] for st in states])
    return np.asarray(deltas), states, lam


def neutral_curve(deltas, lam):
    """d_w(m) / h of each column of ``lam`` by linear interpolation.

    ``lam[i, j]`` is lambda_min(deltas[i], modes[j]); the threshold of mode j
    is the first sign change from positive to non-positive along increasing
    delta, interpolated linearly.  NaN where the mode stays stable on the grid
    (or is unstable from the first point on).
    """
    d = np.asarray(deltas, dtype=float)
    lam = np.asarray(lam, dtype=float)
    if lam.ndim != 2 or lam.shape[0] != d.size:
        raise ValueError(f"lam must have shape (len(deltas), len(modes)) = ({d.size}, ...), "
                         f"got {lam.shape}")
    out = np.full(lam.shape[1], np.nan)
    for j in range(lam.shape[1]):
        col = lam[:, j]
        for i in range(1, d.size):
            if col[i - 1] > 0 >= col[i]:
                t = col[i - 1] / (col[i - 1] - col[i])
                out[j] = d[i - 1] + t * (d[i] - d[i - 1])
                break
    return out
