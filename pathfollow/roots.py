"""Scalar root solves: bisection on a sign, Brent's method, safeguarded Newton.

A root of a scalar test function g on a bracket [lo, hi] where g changes
sign (scipy.optimize.brentq).  Where g is smooth only near its root (a
bordered test function whose border was taken there, an eigenvalue that
changes branch) the bracket is first narrowed by bisection on a sign that is
reliable over the whole bracket (the sign of a determinant), and Brent's
method runs on the narrowed bracket.  Every value of g is kept, so the
caller can read what was computed at the root.

Where the derivative is at hand (an exact eigenvalue derivative), a
safeguarded Newton iteration (:func:`safeguarded_newton`) finds the root of
a decreasing function without a bracket to start from: steps limited to a
factor, kept inside the bracket once the iterates have found one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .nonlinear import NewtonError

__all__ = ["Root", "bracketed_root", "narrow", "safeguard", "quadratic_enough",
           "safeguarded_newton", "ScalarRoot", "NoRoot"]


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


def safeguard(x: float, new: float, lo: float | None, hi: float | None,
              max_ratio: float) -> float:
    """The safeguarded next iterate of a step from ``x`` (> 0) to ``new``.

    At most the factor ``max_ratio`` from x (a non-finite or non-positive
    ``new`` becomes x * max_ratio); inside a known bracket ``(lo, hi)``
    (lo: g > 0, hi: g <= 0), else the bracket's geometric middle; with only
    ``hi`` known, below it (halfway to it in log x, or in x from above).
    """
    if not math.isfinite(new) or new <= 0:
        new = x * max_ratio
    new = min(max(new, x / max_ratio), x * max_ratio)
    if lo is not None and hi is not None and not lo < new < hi:
        new = math.sqrt(lo * hi)
    elif hi is not None and new >= hi:
        new = math.sqrt(x * hi) if x < hi else 0.5 * (x + hi)
    return new


def quadratic_enough(step: float, x: float, xtol: float) -> bool:
    """A Newton correction small enough that the corrected point is converged:
    the error after it is ~ (step / x)^2 relative (quadratic convergence),
    below xtol / 100 when |step| <= x sqrt(xtol) / 10."""
    return abs(step) <= 0.1 * math.sqrt(xtol) * x


@dataclass(frozen=True)
class ScalarRoot:
    """A root by :func:`safeguarded_newton`: ``x`` (the last iterate plus its
    last correction when that exceeded xtol x), ``data`` (what the last
    evaluation returned, at ``at``), ``iterations``."""
    x: float
    at: float
    data: object = field(repr=False)
    iterations: int


class NoRoot(RuntimeError):
    """The function keeps its sign at a bound: ``side`` 'upper' (still
    positive at the upper bound) or 'lower' (already non-positive at the
    lower bound); ``x`` and ``data`` the evaluation there."""

    def __init__(self, message: str, side: str, x: float, data=None):
        super().__init__(message)
        self.side, self.x, self.data = side, x, data


def safeguarded_newton(evaluate, x0: float, *, xtol: float, max_ratio: float,
                       upper: float, lower: float | None = None,
                       max_iter: int = 60) -> ScalarRoot:
    """The root of a decreasing scalar function g(x), x > 0, by safeguarded Newton.

    Parameters
    ----------
    evaluate : callable(x, previous) -> (g, step, data)
        g(x), the proposed correction (Newton's -g / g', or a model's; +inf
        to march up, a negative number to step back) and anything to keep;
        ``previous`` is the previous evaluation's data (None at first).
    x0 : float
        The first iterate.
    xtol : float
        Converged when |step| <= xtol x, or when, after the first
        evaluation, the step is small enough that quadratic convergence puts
        the corrected point within xtol / 100 (:func:`quadratic_enough`).
    max_ratio : float
        The largest factor of one step (:func:`safeguard`); the bracket of
        the evaluated signs (g > 0 below the root) keeps the iterates.
    upper, lower : float
        g > 0 at x >= upper raises NoRoot('upper'); g <= 0 at x <= lower
        raises NoRoot('lower') (the root lies below where the search may start).
    max_iter : int
        Evaluations before NewtonError.

    Returns
    -------
    ScalarRoot
    """
    lo = hi = None
    previous = None
    x = float(x0)
    for k in range(1, max_iter + 1):
        g, step, data = evaluate(x, previous)
        if g > 0:
            lo = x if lo is None else max(lo, x)
        else:
            hi = x if hi is None else min(hi, x)
            if lower is not None and x <= lower:
                raise NoRoot(f"the function is already <= 0 at the lower bound {lower:g}",
                             "lower", x, data)
        if abs(step) <= xtol * x or (quadratic_enough(step, x, xtol) and previous is not None):
            return ScalarRoot(x + (step if abs(step) > xtol * x else 0.0), x, data, k)
        if g > 0 and x >= upper:
            raise NoRoot(f"the function is still > 0 at the upper bound {x:g}", "upper", x, data)
        new = safeguard(x, x + step, lo, hi, max_ratio)
        if g > 0:
            new = min(new, upper)
        if lower is not None:
            new = max(new, lower)
        if new == x:
            return ScalarRoot(x, x, data, k)
        previous, x = data, new
    raise NewtonError(f"safeguarded Newton did not converge in {max_iter} evaluations "
                      f"(last x = {x:g})")
