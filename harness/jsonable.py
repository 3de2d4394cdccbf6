"""One JSON convention for the whole toolkit.

JSON has no infinity: an infinite float (a/l_g = inf, the infinite sheet) is
written as the string ``"inf"`` (``"-inf"``) everywhere, in command-line
output and in file metadata alike, and read back by :func:`unjson_float`.
NaN is never written: a missing value is ``null``.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["jsonable", "unjson_float"]


def jsonable(value):
    """``value`` with infinities as "inf", numpy scalars and arrays as Python
    numbers and lists, tuples as lists; raises ValueError on NaN."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [jsonable(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            raise ValueError("NaN cannot be written: a missing value is None (null)")
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return v
    return value


def unjson_float(value):
    """Inverse of :func:`jsonable` for one number ("inf" -> math.inf)."""
    if value in ("inf", "-inf"):
        return float(value)
    return value
