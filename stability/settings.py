"""How a threshold is computed: one frozen :class:`Settings`, validated once.

Every default and every limit of the solver lives here: the stability model,
the eigen backend, the Chebyshev counts of the mode and of the base state,
the modes searched, the resolution check and its tolerances, and the
bracketing grid in d / h.  :func:`stability.find_threshold`,
:func:`stability.scans.scan`, the stability map, the command lines (their
defaults and help texts) and the result metadata all take a Settings or
derive from one; the numerical core (operator, spectrum) takes its defaults
from :data:`DEFAULTS`.  The numeric fields are checked by the toolkit's one
rule set (:class:`harness.settings.ValidatedSettings`, from :data:`LIMITS`,
:data:`INTEGERS` and :data:`HELP`), the rest and the rules between fields
here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from basestates import N_BASE_DEFAULT, N_BASE_MAX, N_BASE_MIN
from harness.settings import ValidatedSettings, check_number

__all__ = ["Settings", "DEFAULTS", "MODELS", "MIN_MODE", "BACKENDS", "METHODS", "N_MODE_MIN",
           "N_MODE_MAX", "LIMITS", "INTEGERS", "HELP", "SettingsView"]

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

#: (low, high) of every numeric setting; the low bound is excluded for
#: :data:`OPEN_LOW`.  N_base_max is also >= N_base, and the resolution check
#: needs 3N/2 <= N_MODE_MAX (rules of :meth:`Settings._check_rules`)
LIMITS = {
    "N": (N_MODE_MIN, N_MODE_MAX),
    "N_base": (N_BASE_MIN, N_BASE_MAX),
    "N_base_max": (N_BASE_MIN, N_BASE_MAX),
    "delta_lo": (0.0, math.inf),
    "delta_max": (0.0, math.inf),
    "max_step": (1.0, math.inf),
    "m_tol": (0.0, math.inf),
    "ratio": (1.0, math.inf),
    "span": (1.0, math.inf),
    "xtol": (0.0, math.inf),
    "drift_tol": (0.0, math.inf),
    "resolution_tol": (0.0, math.inf),
}
#: the counts (int or numpy integer); the others are finite numbers
INTEGERS = frozenset(("N", "N_base", "N_base_max"))
#: lengths and tolerances > 0, factors > 1
OPEN_LOW = frozenset(LIMITS) - INTEGERS
#: what each numeric setting is (quoted when it is refused)
HELP = {
    "N": "Chebyshev points of the mode f and phi",
    "N_base": "Chebyshev points of the base state",
    "N_base_max": "largest N_base the Newton method raises N_base to, at least N_base",
    "delta_lo": "d / h where the search starts",
    "delta_max": "d / h where the search ends, --d-max",
    "max_step": "largest factor of one Newton step in d / h",
    "m_tol": "tolerance of the minimiser m_c",
    "ratio": "geometric step of the bracketing grid in d / h",
    "span": "modes stable at span x the first threshold are reported stable",
    "xtol": "relative tolerance of the root d_w(m)",
    "drift_tol": "largest drift ratio that passes the resolution check",
    "resolution_tol": "largest relative change of d_w from N to 3N/2 that passes the check",
}
_BASE_WHY = ("the dense Newton Jacobian of the base state is (2N + 2)^2 and the state is "
             "resolved to 1e-10 by N ~ 96-256")


def _why_n(n: int) -> str:
    cost = f" ({n}: ~{(n / 48) ** 3 * 3e-3:.3g} s a solve, hundreds a threshold)" \
        if n < 10 ** 9 else ""
    return (f"the dense eigen-solve costs O(N^3) time and O(N^2) memory{cost} and "
            "lambda_min is converged to 1e-8 by N ~ 24-48 (README, spectral convergence)")


#: why the upper bounds
WHY = {
    "N": _why_n,
    "N_base": _BASE_WHY,
    "N_base_max": _BASE_WHY,
}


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
class Settings(ValidatedSettings):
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
        max(256, N_base), also after :meth:`with_` changes N_base.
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

    LIMITS = LIMITS
    INTEGERS = INTEGERS
    OPEN_LOW = OPEN_LOW
    HELP = HELP
    WHY = WHY

    def _check_rules(self) -> None:
        """After the numeric fields (:data:`LIMITS`): the choices, the modes, the
        flags, and the rules between fields."""
        for name, choices in (("model", MODELS), ("backend", BACKENDS), ("method", METHODS)):
            value = getattr(self, name)
            if not isinstance(value, str) or value not in choices:
                raise ValueError(f"{name} = {value!r}: choose one of {choices}")
        self._set("modes", _modes(self.modes, self.model))
        for name in ("check", "table"):
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name} = {value!r}: must be True or False")
            self._set(name, bool(value))
        if self.N_base_max is None:
            self._set("N_base_max", max(256, self.N_base))
        self._set("N_base_max", check_number("N_base_max", self.N_base_max, self.N_base,
                                             N_BASE_MAX, integer=True,
                                             help=HELP["N_base_max"], why=_BASE_WHY))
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
            self._set("N_base_max", max(self.N_base, top))   # room for the 3/2 check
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
        return base.with_(**overrides) if overrides else base

    def with_(self, **changes) -> "Settings":
        """A copy with some fields changed (validated again); an N_base_max left
        at its default follows a new N_base."""
        if ("N_base" in changes and "N_base_max" not in changes
                and self.N_base_max == max(256, self.N_base)):
            changes["N_base_max"] = None
        return super().with_(**changes)

    def refined(self) -> "Settings":
        """The settings of the resolution check: N and N_base times 3/2 (not
        checked again)."""
        nb = (3 * self.N_base) // 2
        return replace(self, N=(3 * self.N) // 2, N_base=nb,
                       N_base_max=max(nb, self.N_base_max), check=False)

    @classmethod
    def from_dict(cls, d: dict) -> "Settings":
        d = dict(d)
        if "modes" in d:
            d["modes"] = tuple(int(m) for m in d["modes"])
        return super().from_dict(d)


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
