"""How a threshold is computed: one frozen :class:`Settings`, validated once.

Every default and every limit of the solver lives here: the stability model,
the eigen backend, the Chebyshev counts of the mode and of the base state,
the modes searched, the resolution check and its tolerances, and the
bracketing grid in d / h.  :func:`stability.find_threshold`,
:func:`stability.scans.scan`, the stability map, the command lines (their
defaults and help texts) and the result metadata all take a Settings or
derive from one; the numerical core (operator, spectrum) takes its defaults
from :data:`DEFAULTS`.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from basestates import N_BASE_DEFAULT, N_BASE_MAX, N_BASE_MIN

__all__ = ["Settings", "DEFAULTS", "MODELS", "MIN_MODE", "BACKENDS", "METHODS", "N_MODE_MIN",
           "N_MODE_MAX", "SettingsView"]

#: the two linearisations (docs/derivation.md sections 4 and 6): the paper's
#: Eq. 29 and the fully coupled one, which is the default
MODELS = ("paper", "coupled")
#: the smallest azimuthal wavenumber of each model (the coupled model's phi
#: carries rigid in-plane gauges for m = 0, 1)
MIN_MODE = {"paper": 0, "coupled": 2}
#: the eigen solvers of :mod:`stability.eigen`
BACKENDS = ("dense", "sparse", "slepc")
#: the threshold algorithms: Newton on the neutral curve (stability.neutral)
#: and the per-mode sweep with Brent roots (stability.threshold)
METHODS = ("newton", "sweep")
#: fewest Chebyshev points of a mode: a fourth-order operator with four boundary
#: rows per field
N_MODE_MIN = 10
#: most Chebyshev points of a mode: the dense eigen-solve costs O(N^3) and the
#: eigenvalue is converged to its rounding floor (1e-8) by N ~ 24-48
N_MODE_MAX = 256


def _integer(name, value, low, high=None, why=""):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} = {value!r}: must be an integer >= {low}")
    if value < low:
        raise ValueError(f"{name} = {value}: must be an integer >= {low}")
    if high is not None and value > high:
        raise ValueError(f"{name} = {value}: at most {high}; {why}")
    return int(value)


def _positive(name, value, low=0.0):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
            or not (math.isfinite(value) and value > low):
        raise ValueError(f"{name} = {value!r}: must be a finite number > {low:g}")
    return float(value)


def _modes(modes, model) -> tuple:
    if isinstance(modes, (str, bytes)) or not hasattr(modes, "__iter__"):
        raise ValueError(f"modes = {modes!r}: give a sequence of integers (azimuthal "
                         "wavenumbers m)")
    out = []
    for m in modes:
        if isinstance(m, (bool, np.bool_)) or not isinstance(m, (int, np.integer)):
            raise ValueError(f"modes: m = {m!r} is not an integer (azimuthal wavenumbers "
                             "are whole numbers)")
        out.append(int(m))
    if not out:
        raise ValueError("modes is empty: give at least one azimuthal wavenumber")
    if len(set(out)) != len(out):
        dup = sorted({m for m in out if out.count(m) > 1})
        raise ValueError(f"modes: m = {', '.join(map(str, dup))} given more than once")
    low = MIN_MODE[model]
    if min(out) < low:
        raise ValueError(f"modes: m = {min(out)}: the azimuthal wavenumber must be >= {low} "
                         f"for model {model!r}"
                         + (" (m = 0, 1 carry rigid in-plane gauges of phi; use "
                            "model='paper')" if low == 2 else ""))
    return tuple(sorted(out))


@dataclass(frozen=True)
class Settings:
    """Solver settings of a wrinkling threshold (all dimensionless).

    Parameters
    ----------
    model : {'coupled', 'paper'}
        'coupled' is the full linearisation of the FvK equations (default),
        'paper' the paper's Eq. 29 (docs/derivation.md section 4).
    backend : {'dense', 'sparse', 'slepc'}
        Eigen solver: scipy QZ, ARPACK shift-invert, SLEPc shift-invert.
    N : int
        Chebyshev points of the mode f (and phi), >= 10.
    N_base : int
        Chebyshev points of the base state, >= 12.
    modes : sequence of int
        Azimuthal wavenumbers searched; unique integers (>= 2 for the coupled
        model), stored sorted.
    check : bool
        Confirm the threshold at 3N/2 and 3 N_base/2 (drift ratio and change
        of d_w).  Without it the result says "not checked".
    method : {'newton', 'sweep'}
        'newton': Newton on the neutral curve lambda_min(delta, m) = 0 with m
        real and exact derivatives, m* among the integers around the
        minimiser m_c (stability.neutral); 'sweep': every mode bracketed on
        a geometric grid and rooted by Brent's method.
    table : bool
        method 'newton': also compute d_w(m) for every searched mode (the
        sweep always does); otherwise the per-mode table holds the integers
        around m_c that were computed.
    delta_lo, delta_max : float
        The search in d / h starts at delta_lo (every mode stable there) and
        ends at delta_max, the settable bound (``--d-max``) below which a
        mode must go unstable.
    max_step : float
        method 'newton': largest factor of one step in d / h (> 1).
    m_tol : float
        method 'newton': tolerance of the minimiser m_c.
    N_base_max : int or None
        method 'newton': N_base is raised by 3/2 up to this when the base
        state is not resolved (large d / h); >= N_base.  None (the default):
        max(256, N_base).
    ratio : float
        Geometric step of that grid (> 1).
    span : float
        Modes still stable at span x the first threshold are reported stable
        (> 1).
    xtol : float
        Relative tolerance of the root d_w(m).
    drift_tol, resolution_tol : float
        Largest drift ratio and relative N -> 3N/2 change of d_w that pass
        the check.
    """

    model: str = "coupled"
    backend: str = "dense"
    N: int = 48
    N_base: int = N_BASE_DEFAULT
    modes: tuple = tuple(range(2, 15))
    check: bool = True
    method: str = "newton"
    table: bool = False
    delta_lo: float = 2.0
    delta_max: float = 200.0
    max_step: float = 2.0
    m_tol: float = 1e-6
    N_base_max: int | None = None
    ratio: float = 1.15
    span: float = 2.0
    xtol: float = 1e-10
    drift_tol: float = 1e-5
    resolution_tol: float = 1e-4

    def __post_init__(self):
        if self.model not in MODELS:
            raise ValueError(f"model = {self.model!r}: choose one of {MODELS}")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend = {self.backend!r}: choose one of {BACKENDS}")
        if self.method not in METHODS:
            raise ValueError(f"method = {self.method!r}: choose one of {METHODS}")
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen)
        set_("N", _integer("N", self.N, N_MODE_MIN, N_MODE_MAX,
                           f"the dense eigen-solve costs O(N^3) time and O(N^2) memory "
                           f"({self.N}: ~{(self.N / 48) ** 3 * 3e-3:.3g} s a solve, "
                           "hundreds a threshold) and lambda_min is converged to 1e-8 "
                           "by N ~ 24-48 (README, spectral convergence)"))
        set_("N_base", _integer("N_base", self.N_base, N_BASE_MIN, N_BASE_MAX,
                                "the dense Newton Jacobian of the base state is (2N + 2)^2 "
                                "and the state is resolved to 1e-10 by N ~ 96-256"))
        set_("modes", _modes(self.modes, self.model))
        if not isinstance(self.check, (bool, np.bool_)):
            raise ValueError(f"check = {self.check!r}: must be True or False")
        set_("check", bool(self.check))
        if not isinstance(self.table, (bool, np.bool_)):
            raise ValueError(f"table = {self.table!r}: must be True or False")
        set_("table", bool(self.table))
        if self.N_base_max is None:
            set_("N_base_max", max(256, self.N_base))
        set_("N_base_max", _integer("N_base_max", self.N_base_max, self.N_base, N_BASE_MAX,
                                    "the base state's N may not exceed it"))
        if self.check and (3 * self.N) // 2 > N_MODE_MAX:
            raise ValueError(f"N = {self.N}: the resolution check solves at 3N/2 = "
                             f"{(3 * self.N) // 2} > {N_MODE_MAX}; use N <= "
                             f"{(2 * N_MODE_MAX) // 3} or check=False (--no-check)")
        if self.check and (3 * self.N_base_max) // 2 > N_BASE_MAX:
            top = (2 * N_BASE_MAX) // 3
            if self.N_base > top:
                raise ValueError(f"N_base = {self.N_base}: the resolution check solves the "
                                 f"base state at 3 N_base/2 > {N_BASE_MAX}; use N_base <= "
                                 f"{top} or check=False (--no-check)")
            set_("N_base_max", max(self.N_base, top))   # room for the 3/2 check
        for name in ("delta_lo", "delta_max", "xtol", "drift_tol", "resolution_tol",
                     "m_tol"):
            set_(name, _positive(name, getattr(self, name)))
        for name in ("ratio", "span", "max_step"):
            set_(name, _positive(name, getattr(self, name), 1.0))
        if not self.delta_lo < self.delta_max:
            raise ValueError(f"delta_lo = {self.delta_lo:g} must be below delta_max = "
                             f"{self.delta_max:g}")

    @classmethod
    def make(cls, settings: "Settings | None" = None, **overrides) -> "Settings":
        """``settings`` (default: the defaults) with some fields replaced."""
        base = DEFAULTS if settings is None else settings
        if not isinstance(base, Settings):
            raise TypeError(f"settings must be a stability.Settings, got "
                            f"{type(base).__name__}")
        unknown = sorted(set(overrides) - {f.name for f in fields(cls)})
        if unknown:
            raise TypeError(f"unknown setting(s) {', '.join(unknown)}; the settings are "
                            + ", ".join(f.name for f in fields(cls)))
        return replace(base, **overrides) if overrides else base

    def with_(self, **changes) -> "Settings":
        """A copy with some fields changed (validated again)."""
        return Settings.make(self, **changes)

    def refined(self) -> "Settings":
        """The settings of the resolution check: N and N_base times 3/2."""
        nb = (3 * self.N_base) // 2
        return replace(self, N=(3 * self.N) // 2, N_base=nb,
                       N_base_max=max(nb, self.N_base_max))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["modes"] = list(self.modes)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Settings":
        d = dict(d)
        d["modes"] = tuple(int(m) for m in d["modes"])
        return cls(**d)


#: the defaults, for the numerical core's keyword arguments
DEFAULTS = Settings()


class SettingsView:
    """Read-through properties of a result that carries ``settings``."""

    settings: Settings

    @property
    def model(self) -> str:
        return self.settings.model

    @property
    def backend(self) -> str:
        return self.settings.backend

    @property
    def N(self) -> int:
        return self.settings.N

    @property
    def method(self) -> str:
        return self.settings.method

    @property
    def N_base(self) -> int:
        return self.settings.N_base
