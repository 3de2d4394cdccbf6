"""Parameters: a sheet in SI units and the dimensionless problem it defines.

Units (docs/derivation.md section 1; paper Eqs. 2, 32):

    B   = E h^3 / (12 (1 - nu^2))        bending stiffness            [N m]
    l_g = (B / (rho g))^(1/4)             elasto-gravitational length  [m]
    tau = mu a h / l_g^2                  relative frictional stress   [-]
    A   = a / l_g,   x0 = r_ind / l_g,    delta = d / h

The numerical core only ever sees a :class:`Problem` (dimensionless); a
:class:`Sheet` is the SI edge that creates one and converts results back.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, replace

__all__ = ["Sheet", "Problem", "MATERIALS", "OUTER_CONDITIONS", "SLIP_MODES"]

OUTER_CONDITIONS = ("sliding", "clamped")
#: the contact region on the loading branch: a sliding zone R < r < r* and a
#: stuck zone beyond ('partial', the physical loading branch), or sliding
#: everywhere ('complete', the paper's Sec. V assumption)
SLIP_MODES = ("partial", "complete")

#: Table I of the paper (E [Pa], nu, rho [kg/m^3], mu) and the urethane sheet
#: of Sec. II A, whose density the paper does not give (pass ``rho``).
MATERIALS = {
    "htv4000": dict(E=756e3, nu=0.34, rho=1142.0, mu=0.34),
    "mold_star_15": dict(E=477e3, nu=0.47, rho=1127.0, mu=0.32),
    "elite_double_8": dict(E=226e3, nu=0.49, rho=1030.0, mu=0.44),
    "ecoflex_00_20": dict(E=44e3, nu=0.43, rho=1053.0, mu=0.56),
    "urethane": dict(E=3780e3, nu=0.29, rho=None, mu=None),
}


def _number(name: str, value) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        raise ValueError(f"{name} = {value!r}: must be a number")
    if value != 0 and abs(value) < sys.float_info.min:
        raise ValueError(f"{name} = {value!r} is subnormal (below {sys.float_info.min:.3g}), "
                         "where arithmetic loses its digits: give 0 or a normal number")


def _check_nu(nu: float) -> None:
    _number("nu", nu)
    if not (-1.0 < nu <= 0.5):
        raise ValueError(
            f"nu = {nu}: Poisson's ratio must lie in (-1, 0.5] for an "
            "isotropic elastic sheet (0.5 is incompressible rubber)")


def _positive(name: str, value: float, hint: str = "") -> None:
    _number(name, value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value}: must be a positive finite number{hint}")


@dataclass(frozen=True)
class Problem:
    """The dimensionless lifted-sheet problem.

    Parameters
    ----------
    nu : float
        Poisson's ratio, in (-1, 0.5].
    x0 : float
        Indenter radius over l_g, > 0 (a point indenter gives an r^2 log r
        singularity that costs spectral accuracy; docs/derivation.md section 2).
    A : float
        Sheet radius over l_g, ``math.inf`` allowed; must exceed x0.
    tau : float
        Relative frictional stress mu a h / l_g^2 (Eq. 32), >= 0.  With
        ``A = inf`` it is the formal limit of fixed tau (the friction
        traction tau x / A vanishes pointwise, its integral does not).
    outer : {'sliding', 'clamped'}
        In-plane condition at the detachment line: 'sliding' couples to the
        planar frictional contact region (docs/derivation.md section 3), 'clamped'
        is the paper's u_r(R) = 0 (Eq. 22).
    gravity : float
        Multiplier of the self-weight term (1 for the heavy sheet, 0 for a
        weightless membrane; then lengths are in any unit L and the radius
        is fixed, see :func:`basestates.lifted.solve_fixed_radius`).
    slip : {'partial', 'complete'}
        The contact region under monotone loading from a flat, unstressed
        sheet (docs/derivation.md section 3): 'partial' slides in
        R < r < r* against Coulomb friction and is stuck (unstressed) beyond,
        until r* reaches a at d = d* (:func:`basestates.slip_onset`);
        'complete' slides everywhere (the paper's Sec. V).  They differ only
        for a finite sheet with friction: with tau = 0, or with A = inf at
        fixed tau (friction per unit area tau / A = 0), r* is infinite and
        both are the complete-slip state.  Unloading is not modelled.
    """

    nu: float = 0.47
    x0: float = 0.3
    A: float = math.inf
    tau: float = 0.0
    outer: str = "sliding"
    gravity: float = 1.0
    slip: str = "partial"

    def __post_init__(self):
        _check_nu(self.nu)
        _positive("x0 (r_ind / l_g)", self.x0,
                  "; for a near-point load use a small indenter such as x0 = 0.1 (below "
                  "~0.05 the r^2 log r layer at the indenter needs N_base > 96)")
        _number("A (a / l_g)", self.A)
        if not (self.A > self.x0):
            raise ValueError(
                f"A = a / l_g = {self.A} must exceed x0 = r_ind / l_g = {self.x0}: "
                "the indenter (lifted region) is wider than the sheet")
        _number("tau", self.tau)
        if not (math.isfinite(self.tau) and self.tau >= 0):
            raise ValueError(f"tau = {self.tau}: the frictional stress mu a h / l_g^2 must "
                             "be finite and >= 0 (mu >= 0)")
        if self.outer not in OUTER_CONDITIONS:
            raise ValueError(f"outer = {self.outer!r}: choose one of {OUTER_CONDITIONS}")
        if self.slip not in SLIP_MODES:
            raise ValueError(f"slip = {self.slip!r}: choose one of {SLIP_MODES} (the "
                             "contact region partly stuck on loading, or sliding everywhere)")
        _number("gravity", self.gravity)
        if not self.gravity >= 0:
            raise ValueError(f"gravity = {self.gravity}: must be >= 0")

    @property
    def friction(self) -> float:
        """The friction traction per unit length tau / A = mu h / l_g (0 for A = inf)."""
        return 0.0 if math.isinf(self.A) else self.tau / self.A

    @property
    def kappa(self) -> float:
        """Stretching-to-bending ratio 12 (1 - nu^2) = E h^3 / B."""
        return 12.0 * (1.0 - self.nu ** 2)

    def with_(self, **changes) -> "Problem":
        """A copy with some groups changed (validated again)."""
        return replace(self, **changes)


@dataclass(frozen=True)
class Sheet:
    """A heavy elastic disk in SI units.

    Parameters
    ----------
    E : Young's modulus [Pa];  nu : Poisson's ratio;  rho : density [kg/m^3];
    h : thickness [m];  a : radius [m];  mu : friction coefficient [-];
    r_ind : indenter radius [m];  g : gravity [m/s^2].
    """

    E: float
    nu: float
    rho: float
    h: float
    a: float
    mu: float = 0.0
    r_ind: float = 1e-3
    g: float = 9.81

    def __post_init__(self):
        _check_nu(self.nu)
        for name in ("E", "rho", "h", "a", "r_ind", "g"):
            _positive(name, getattr(self, name), " (SI units)")
        _number("mu", self.mu)
        if not (math.isfinite(self.mu) and self.mu >= 0):
            raise ValueError(f"mu = {self.mu}: the friction coefficient must be finite and "
                             ">= 0")
        if self.r_ind >= self.a:
            raise ValueError(f"r_ind = {self.r_ind} m must be smaller than the sheet "
                             f"radius a = {self.a} m")

    @classmethod
    def from_material(cls, name: str, *, h: float, a: float, r_ind: float = 1e-3,
                      mu: float | None = None, rho: float | None = None,
                      g: float = 9.81) -> "Sheet":
        """A sheet of a named material (keys of :data:`MATERIALS`).

        ``mu`` and ``rho`` default to the paper's values (Table I)."""
        key = name.lower().replace(" ", "_").replace("-", "_")
        if key not in MATERIALS:
            raise ValueError(f"material {name!r} unknown; choose one of {sorted(MATERIALS)}")
        m = MATERIALS[key]
        rho = m["rho"] if rho is None else rho
        mu = m["mu"] if mu is None else mu
        if rho is None:
            raise ValueError(f"material {name!r}: the paper gives no density; pass rho "
                             "(--rho) in kg/m^3")
        if mu is None:
            raise ValueError(f"material {name!r}: the paper gives no friction "
                             "coefficient; pass mu (--mu)")
        return cls(E=m["E"], nu=m["nu"], rho=rho, h=h, a=a, mu=mu, r_ind=r_ind, g=g)

    @property
    def B(self) -> float:
        """Bending stiffness E h^3 / (12 (1 - nu^2)) [N m]."""
        return self.E * self.h ** 3 / (12.0 * (1.0 - self.nu ** 2))

    @property
    def l_g(self) -> float:
        """Elasto-gravitational length (B / (rho g))^(1/4) [m] (Eq. 2)."""
        return (self.B / (self.rho * self.g)) ** 0.25

    @property
    def tau(self) -> float:
        """Relative frictional stress mu a h / l_g^2 (Eq. 32)."""
        return self.mu * self.a * self.h / self.l_g ** 2

    @property
    def A(self) -> float:
        return self.a / self.l_g

    @property
    def x0(self) -> float:
        return self.r_ind / self.l_g

    @property
    def stress_unit(self) -> float:
        """B / (h l_g^2) [Pa]: the unit of the dimensionless stresses."""
        return self.B / (self.h * self.l_g ** 2)

    @property
    def force_unit(self) -> float:
        """rho g h l_g^2 [N]: the unit of the dimensionless lift force."""
        return self.rho * self.g * self.h * self.l_g ** 2

    def problem(self, outer: str = "sliding", slip: str = "partial") -> Problem:
        """The dimensionless problem of this sheet."""
        return Problem(nu=self.nu, x0=self.x0, A=self.A, tau=self.tau, outer=outer, slip=slip)
