"""The one bracketed root solve: bisection on a sign, then Brent's method.

A root of a scalar test function g on a bracket [lo, hi] where g changes
sign (scipy.optimize.brentq).  Where g is smooth only near its root (a
bordered test function whose border was taken there, an eigenvalue that
changes branch) the bracket is first narrowed by bisection on a sign that is
reliable over the whole bracket (the sign of a determinant), and Brent's
method runs on the narrowed bracket.  Every value of g is kept, so the
caller can read what was computed at the root.
"""
from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Root", "bracketed_root", "narrow"]


def narrow(sign, lo: float, hi: float, width: float):
    """Bisect ``[lo, hi]`` on ``sign(x)`` (a value that differs at the two ends)
    until ``hi - lo <= width``.  Returns the narrowed ``(lo, hi)``; raises
    ValueError when the sign is the same at both ends."""
    s_lo, s_hi = sign(lo), sign(hi)
    if s_lo == s_hi:
        raise ValueError(f"no sign change in [{lo:.6g}, {hi:.6g}]")
    while hi - lo > width:
        mid = 0.5 * (lo + hi)
        if sign(mid) == s_lo:
            lo = mid
        else:
            hi = mid
    return lo, hi


@dataclass(frozen=True)
class Root:
    """The root ``x`` of g, and every value of g computed on the way
    (``values[x]``: whatever g's evaluation returned, see bracketed_root)."""
    x: float
    values: dict = field(repr=False)

    @property
    def at_root(self):
        return self.values[self.x]


def bracketed_root(g, lo: float, hi: float, *, xtol: float, rtol: float = 1e-13,
                   value=None) -> Root:
    """The root of ``g`` in ``[lo, hi]`` by Brent's method.

    Parameters
    ----------
    g : callable(x) -> object
        Evaluated once per x (kept in ``Root.values``); ``value(g(x))`` is the
        scalar whose sign changes (default: g(x) itself).
    lo, hi : float
        The bracket: the scalar must have opposite signs at the two ends
        (else ValueError).
    xtol, rtol : float
        Brent's tolerances (scipy.optimize.brentq).

    Returns
    -------
    Root
    """
    value = value or (lambda v: v)
    cache = {}

    def scalar(x):
        x = float(x)
        if x not in cache:
            cache[x] = g(x)
        return float(value(cache[x]))

    a, b = scalar(lo), scalar(hi)
    if a == 0.0:
        return Root(float(lo), cache)
    if b == 0.0:
        return Root(float(hi), cache)
    if (a > 0) == (b > 0):
        raise ValueError(f"no sign change in [{lo:.6g}, {hi:.6g}] ({a:.3g}, {b:.3g})")
    from scipy.optimize import brentq       # on first use: scipy.optimize is slow to import
    x = float(brentq(scalar, lo, hi, xtol=xtol, rtol=rtol))
    scalar(x)
    return Root(x, cache)
