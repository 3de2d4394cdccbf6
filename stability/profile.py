"""Base-state fields seen by the perturbation operator.

The operator reads a base state through one protocol, :class:`BaseFields`:
the interval [x_in, x_out] (lengths in l_g), Poisson's ratio ``nu``, the
sheet radius ``A`` (for the phi condition at the edge), the front
``slip_front`` of a partially slipping contact region (inf when it all
slides) and ``sample(x)``,
which returns sigma_rr, sigma_tt (in B / (h l_g^2)) and, for the coupled
model, the base slope W0' and curvature W0'' at the points x.  A computed
:class:`basestates.BaseState` implements it (evaluated spectrally); so does
:class:`Profile`, samples supplied by the user (finite-element stresses,
analytic fields).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from basestates import chebyshev as cheb

__all__ = ["Profile", "BaseFields"]


@runtime_checkable
class BaseFields(Protocol):
    """What :func:`stability.operator.assemble` reads of a base state."""

    @property
    def x_in(self) -> float: ...

    @property
    def x_out(self) -> float: ...

    @property
    def nu(self) -> float | None: ...

    @property
    def A(self) -> float: ...

    @property
    def slip_front(self) -> float: ...

    def sample(self, x) -> dict: ...


@dataclass(frozen=True, eq=False)
class Profile:
    """A sampled axisymmetric base state on [x[0], x[-1]] (dimensionless).

    Parameters
    ----------
    x : array, strictly increasing, x[0] >= 0
    sigma_rr, sigma_tt : arrays (or scalars, for a uniform field)
    slope, curvature : optional arrays W0', W0'' (needed by the coupled model)
    nu : optional Poisson's ratio (needed by the coupled model)
    A : sheet radius over l_g for the phi condition at the edge (default inf)
    slip_front : x* of a partially slipping contact region (default inf: the
        whole contact region slides)

    Samples on the Chebyshev points of the second kind of [x[0], x[-1]] are
    interpolated spectrally (barycentric); any other samples by a not-a-knot
    cubic spline (fourth-order accurate).
    """

    x: np.ndarray
    sigma_rr: np.ndarray
    sigma_tt: np.ndarray
    slope: np.ndarray | None = None
    curvature: np.ndarray | None = None
    nu: float | None = None
    A: float = math.inf
    slip_front: float = math.inf
    _interp: dict = field(default=None, init=False, repr=False)

    def __post_init__(self):
        try:
            x = np.asarray(self.x, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"Profile.x = {self.x!r}: give an array of numbers") from None
        if x.ndim != 1 or x.size < 2:
            raise ValueError(f"Profile.x must be a 1-D array of >= 2 points (got shape "
                             f"{x.shape})")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"Profile.x has {int(np.sum(~np.isfinite(x)))} non-finite "
                             "value(s) (NaN or inf): x = r / l_g must be finite")
        if np.any(np.diff(x) <= 0):
            raise ValueError("Profile.x must increase strictly")
        if x[0] < 0:
            raise ValueError(f"Profile.x starts at {x[0]} < 0: x = r / l_g is a radius")
        x.setflags(write=False)
        object.__setattr__(self, "x", x)
        for name in ("sigma_rr", "sigma_tt", "slope", "curvature"):
            v = getattr(self, name)
            if v is None:
                continue
            try:
                v = np.asarray(v, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"Profile.{name}: give an array of numbers") from None
            if v.ndim > 1 or (v.ndim == 1 and v.size != x.size):
                raise ValueError(f"Profile.{name} has {v.size} values for {x.size} points "
                                 "of x (give one per point, or a scalar)")
            v = np.broadcast_to(v, x.shape).copy()
            if not np.all(np.isfinite(v)):
                raise ValueError(f"Profile.{name} has non-finite values")
            v.setflags(write=False)
            object.__setattr__(self, name, v)
        if self.nu is not None:
            if isinstance(self.nu, bool) or not isinstance(self.nu, (int, float)) \
                    or not -1.0 < self.nu <= 0.5:
                raise ValueError(f"Profile.nu = {self.nu!r}: Poisson's ratio must lie in "
                                 "(-1, 0.5]")
        x_out = float(x[-1])
        for name in ("A", "slip_front"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) \
                    or math.isnan(v):
                raise ValueError(f"Profile.{name} = {v!r}: give a number (inf for none)")
            object.__setattr__(self, name, float(v))
        if not self.A > x_out:
            raise ValueError(f"Profile.A = {self.A!r}: the sheet radius must exceed the "
                             f"profile's end x[-1] = {x_out:g} (the flat annulus x[-1] < x < A "
                             "lies beyond it); inf for an unbounded sheet")
        if not math.isinf(self.slip_front) and not x_out < self.slip_front < self.A:
            raise ValueError(f"Profile.slip_front = {self.slip_front!r}: the stick front lies "
                             f"in the contact region x[-1] = {x_out:g} < x* < A = {self.A:g}; "
                             "inf when the whole contact region slides")
        object.__setattr__(self, "_interp", {})

    @property
    def x_in(self) -> float:
        return float(self.x[0])

    @property
    def x_out(self) -> float:
        return float(self.x[-1])

    def _is_chebyshev(self) -> bool:
        ref = cheb.to_interval(cheb.nodes(self.x.size), self.x_in, self.x_out)
        return bool(np.allclose(self.x, ref, rtol=0, atol=1e-12 * max(1.0, self.x_out)))

    def evaluate(self, name: str, xq) -> np.ndarray:
        """One field at the points ``xq``."""
        v = getattr(self, name)
        if v is None:
            raise ValueError(f"the coupled model needs Profile.{name} (W0' and W0''); "
                             "give slope= and curvature= or use model='paper'")
        if np.ptp(v) == 0.0:
            return np.full(np.shape(xq), v[0])
        if self._is_chebyshev():
            s = 2.0 * (np.asarray(xq) - self.x_in) / (self.x_out - self.x_in) - 1.0
            return cheb.interp(self.x.size, s) @ v
        if name not in self._interp:
            from scipy.interpolate import CubicSpline    # on use: slow to import
            self._interp[name] = CubicSpline(self.x, v)
        return self._interp[name](xq)

    def sample(self, x) -> dict:
        """sigma_rr, sigma_tt, slope, curvature at x (slope, curvature None if not given)."""
        out = dict(sigma_rr=self.evaluate("sigma_rr", x), sigma_tt=self.evaluate("sigma_tt", x))
        for k in ("slope", "curvature"):
            out[k] = None if getattr(self, k) is None else self.evaluate(k, x)
        return out
