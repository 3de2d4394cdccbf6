"""Base-state fields seen by the perturbation operator.

The operator needs, on [x_in, x_out] (dimensionless, lengths in l_g, stresses in
B / (h l_g^2), deflection in h): sigma_rr, sigma_tt and, for the coupled model,
the base slope W0' and curvature W0''.  They come either from a computed
:class:`basestates.BaseState` (evaluated spectrally) or from samples supplied by
the user (:class:`Profile`), e.g. finite-element stresses or analytic fields.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from basestates import BaseState, chebyshev as cheb

__all__ = ["Profile", "Fields", "fields_of"]


@dataclass(frozen=True, eq=False)
class Profile:
    """A sampled axisymmetric base state on [x[0], x[-1]] (dimensionless).

    Parameters
    ----------
    x : array, strictly increasing, x[0] >= 0
    sigma_rr, sigma_tt : arrays (or scalars, for a uniform field)
    slope, curvature : optional arrays W0', W0'' (needed by the coupled model)
    nu : optional Poisson's ratio (needed by the coupled model)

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
    _interp: dict = field(default=None, init=False, repr=False)

    def __post_init__(self):
        x = np.asarray(self.x, dtype=float)
        if x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0):
            raise ValueError("Profile.x must be a 1-D strictly increasing array of >= 2 points")
        if x[0] < 0:
            raise ValueError(f"Profile.x starts at {x[0]} < 0: x = r / l_g is a radius")
        object.__setattr__(self, "x", x)
        for name in ("sigma_rr", "sigma_tt", "slope", "curvature"):
            v = getattr(self, name)
            if v is None:
                continue
            v = np.broadcast_to(np.asarray(v, dtype=float), x.shape).copy()
            if not np.all(np.isfinite(v)):
                raise ValueError(f"Profile.{name} has non-finite values")
            object.__setattr__(self, name, v)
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
            self._interp[name] = CubicSpline(self.x, v)
        return self._interp[name](xq)


@dataclass(frozen=True, eq=False)
class Fields:
    """Base fields on the operator's own points."""

    x_in: float
    x_out: float
    nu: float | None
    sample: object  # callable(x) -> dict(sigma_rr, sigma_tt, slope, curvature)


def fields_of(base) -> Fields:
    """Wrap a BaseState or a Profile as :class:`Fields`."""
    if isinstance(base, BaseState):
        if not base.converged:
            raise ValueError(
                f"the base state at d/h = {base.delta:g} did not converge (residual "
                f"{base.residual:.2e}, tail {base.tail:.2e}); raise N of the base state")

        def sample(xq):
            d = base.lifted(xq)
            return dict(sigma_rr=d["sigma_rr"], sigma_tt=d["sigma_tt"],
                        slope=d["slope"], curvature=d["curvature"])
        return Fields(base.problem.x0, base.X, base.problem.nu, sample)
    if isinstance(base, Profile):
        def sample(xq, p=base):
            out = dict(sigma_rr=p.evaluate("sigma_rr", xq), sigma_tt=p.evaluate("sigma_tt", xq))
            for k in ("slope", "curvature"):
                out[k] = None if getattr(p, k) is None else p.evaluate(k, xq)
            return out
        return Fields(base.x_in, base.x_out, base.nu, sample)
    raise TypeError(f"expected a basestates.BaseState or stability.Profile, got {type(base).__name__}")
