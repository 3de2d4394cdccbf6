"""The base-state result: the whole radial profile of the lifted sheet."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from . import chebyshev as cheb
from . import contact
from .sheet import Problem, Sheet

__all__ = ["BaseState", "RadialProfile", "BASE_TAIL_TOL", "Unresolved", "lifted_fields"]

#: Chebyshev coefficient tail above which a base state is flagged unresolved.
BASE_TAIL_TOL = 1e-7


class Unresolved(ValueError):
    """A base state is not resolved on its grid (Chebyshev tail above
    BASE_TAIL_TOL): raised when its fields are asked for, or when a search
    needs it resolved.  ``delta`` and ``N`` say where."""

    def __init__(self, message: str, delta: float | None = None, N: int | None = None):
        super().__init__(message)
        self.delta, self.N = delta, N


def lifted_fields(N, W, Psi, x0, X, x) -> dict:
    """W, W', W'', Psi, Psi', sigma_rr, sigma_tt at the points x of [x0, X] from
    the values W, Psi on the N Chebyshev nodes (barycentric interpolation).

    Holomorphic in W, Psi and X: with a complex X (a complex-step
    perturbation) the points x = x0 + (X - x0)(s + 1)/2 are complex and the
    reference points s their real parts.
    """
    x = np.asarray(x)
    s = np.real(2.0 * (x - x0) / (X - x0) - 1.0)
    E = cheb.interp(N, s)
    c = 2.0 / (X - x0)
    D1, D2 = cheb.diff(N, 1), cheb.diff(N, 2)
    Psi_x = E @ Psi
    dPsi = c * (E @ (D1 @ Psi))
    return dict(x=x, W=E @ W, slope=c * (E @ (D1 @ W)), curvature=c * c * (E @ (D2 @ W)),
                Psi=Psi_x, dPsi=dPsi, sigma_rr=Psi_x / x, sigma_tt=dPsi)


def line_reaction(N, W, x0, X):
    """-W'''(X^-) from the values W on the N Chebyshev nodes of [x0, X]
    (holomorphic in W and X, like :func:`lifted_fields`)."""
    c = 2.0 / (X - x0)
    return -c ** 3 * (cheb.diff(N, 3)[-1] @ W)


def _frozen_array(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class RadialProfile:
    """The axisymmetric state from the indenter edge to the sheet edge.

    Dimensionless (docs/derivation.md section 1): x = r / l_g, W = w / h,
    slope = dW/dx, curvature = d2W/dx2, sigma_rr and sigma_tt in
    B / (h l_g^2), u_r in h^2 / l_g; ``region`` is 0 in the lifted disk and
    1 in the contact region.  Arrays are read-only.
    """

    x: np.ndarray
    W: np.ndarray
    slope: np.ndarray
    curvature: np.ndarray
    sigma_rr: np.ndarray
    sigma_tt: np.ndarray
    u_r: np.ndarray
    region: np.ndarray

    def __post_init__(self):
        for f in fields(self):
            v = np.array(getattr(self, f.name), dtype=int if f.name == "region" else float)
            v.setflags(write=False)
            object.__setattr__(self, f.name, v)

    @property
    def names(self) -> tuple:
        return tuple(f.name for f in fields(self))

    def to_dict(self) -> dict:
        """The arrays by name (read-only views)."""
        return {n: getattr(self, n) for n in self.names}

    def to_si(self, sheet: Sheet) -> dict:
        """r, w [m], slope [-], curvature [1/m], sigma_rr, sigma_tt [Pa], u_r [m], region."""
        lg, h = sheet.l_g, sheet.h
        return dict(r=self.x * lg, w=self.W * h, slope=self.slope * h / lg,
                    curvature=self.curvature * h / lg ** 2,
                    sigma_rr=self.sigma_rr * sheet.stress_unit,
                    sigma_tt=self.sigma_tt * sheet.stress_unit,
                    u_r=self.u_r * h ** 2 / lg, region=self.region)


@dataclass(frozen=True, eq=False)
class BaseState:
    """A converged (or flagged) axisymmetric state at lift delta = d / h.

    Attributes
    ----------
    problem : Problem
    delta : float           d / h
    N : int                 Chebyshev points in the lifted disk
    X : float               detachment radius R / l_g
    F : float               lift force F / (rho g h l_g^2)
    W, Psi : ndarray        values on the N Chebyshev nodes of [x0, X] (read-only)
    residual : float        inf-norm of the collocation residual over max(1, |u|)
    iterations : int        Newton iterations used
    tail : float            Chebyshev coefficient tail of W and Psi (relative)

    A BaseState is also what the perturbation operator reads (the field
    protocol of :mod:`stability.profile`): ``x_in``, ``x_out``, ``nu``, ``A``,
    ``slip_front``, ``friction``, ``line_reaction`` and ``sample(x)``.
    """

    problem: Problem
    delta: float
    N: int
    X: float
    F: float
    W: np.ndarray = field(repr=False)
    Psi: np.ndarray = field(repr=False)
    residual: float = 0.0
    iterations: int = 0
    tail: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "W", _frozen_array(self.W))
        object.__setattr__(self, "Psi", _frozen_array(self.Psi))

    @property
    def converged(self) -> bool:
        """Both fields resolved (tail < BASE_TAIL_TOL) and finite.

        Newton convergence itself is not in question: a state exists only if
        its Newton iteration converged (else NewtonError).  The residual is
        reported, not tested: its rounding floor grows like N^4 with the
        third-derivative rows, so a fixed bound would reject good states."""
        return bool(self.tail < BASE_TAIL_TOL and math.isfinite(self.X)
                    and math.isfinite(self.F))

    @property
    def x(self) -> np.ndarray:
        """The Chebyshev nodes in x = r / l_g."""
        return cheb.to_interval(cheb.nodes(self.N), self.problem.x0, self.X)

    @property
    def vector(self) -> np.ndarray:
        """Newton unknowns (W, Psi, F, X), the seed of a continuation step."""
        return np.concatenate([self.W, self.Psi, [self.F, self.X]])

    # -- the field protocol read by the perturbation operator ----------------

    @property
    def x_in(self) -> float:
        return self.problem.x0

    @property
    def x_out(self) -> float:
        return self.X

    @property
    def nu(self) -> float:
        return self.problem.nu

    @property
    def A(self) -> float:
        return self.problem.A

    def sample(self, x) -> dict:
        """sigma_rr, sigma_tt, slope, curvature at x in [x0, X]; refuses an
        unresolved state (the operator would inherit its error)."""
        if not self.converged:
            raise Unresolved(
                f"the base state at d/h = {self.delta:g} did not converge (residual "
                f"{self.residual:.2e}, tail {self.tail:.2e}); raise N of the base state",
                self.delta, self.N)
        d = self.lifted(x)
        return {k: d[k] for k in ("sigma_rr", "sigma_tt", "slope", "curvature")}

    # ----------------------------------------------------------------------

    def lifted(self, x) -> dict:
        """W, W', W'', Psi, Psi', sigma_rr, sigma_tt at points x in [x0, X]."""
        x = np.asarray(x, dtype=float)
        if np.any(x < self.problem.x0 - 1e-12) or np.any(x > self.X + 1e-12):
            raise ValueError("lifted(x) takes x in [x0, X]; use profile() for the contact region")
        return lifted_fields(self.N, self.W, self.Psi, self.problem.x0, self.X, x)

    @property
    def friction(self) -> float:
        """The friction traction per unit area where the sheet slides next to the
        detachment line, tau / A (``Problem.friction``; 0 frictionless)."""
        return self.problem.friction

    @property
    def line_reaction(self) -> float:
        """The plane's line reaction at the detachment line, -W'''(X^-) (> 0:
        compressive)."""
        return line_reaction(self.N, self.W, self.problem.x0, self.X)

    @property
    def sigma_rr_X(self) -> float:
        """Radial stress at the detachment line, Psi(X) / X."""
        return float(self.Psi[-1] / self.X)

    @property
    def slip_front(self) -> float:
        """r* / l_g, the outer end of the sliding zone of partial slip; inf when
        the whole sheet slides (``problem.slip = 'complete'``, no friction per
        unit area, or r* beyond the edge).  The loading branch only."""
        return float(np.real(contact.slip_front(self.problem, self.X, self.sigma_rr_X)))

    @property
    def complete_slip(self) -> bool:
        """The whole contact region slides (r* = inf)."""
        return math.isinf(self.slip_front)

    @property
    def slip_front_over_lg(self) -> float | None:
        """r* / l_g for the result files: None when the whole sheet slides."""
        return None if self.complete_slip else self.slip_front

    def profile(self, n_lifted: int = 201, n_contact: int = 201,
                x_max: float | None = None) -> RadialProfile:
        """The radial profile from the indenter edge to the sheet edge.

        ``n_lifted`` points in the lifted disk, ``n_contact`` in the contact
        region (none for the clamped outer condition).  With A = inf the
        contact region is drawn to ``x_max`` (default 4 X).
        """
        p = self.problem
        xl = cheb.to_interval(np.linspace(-1.0, 1.0, n_lifted), p.x0, self.X)
        L = self.lifted(xl)
        out = {k: L[k] for k in ("x", "W", "slope", "curvature", "sigma_rr", "sigma_tt")}
        region = np.zeros(n_lifted, dtype=int)
        if p.outer == "sliding":
            xe = min(p.A, x_max if x_max is not None else 4.0 * self.X)
            xc = np.linspace(self.X, xe, n_contact)[1:]
            srr, stt = contact.stresses(p, self.X, self.sigma_rr_X, xc)
            zeros = np.zeros_like(xc)
            for k, v in (("x", xc), ("W", zeros), ("slope", zeros), ("curvature", zeros),
                         ("sigma_rr", srr), ("sigma_tt", stt)):
                out[k] = np.concatenate([out[k], v])
            region = np.concatenate([region, np.ones(xc.size, dtype=int)])
        out["u_r"] = contact.radial_displacement(p, out["x"], out["sigma_rr"], out["sigma_tt"])
        return RadialProfile(region=region, **out)

    def summary(self) -> dict:
        """Scalars of the state (dimensionless)."""
        return dict(delta=self.delta, R_over_lg=self.X, F_tilde=self.F, N=self.N,
                    sigma_rr_R=self.sigma_rr_X,
                    sigma_tt_R=float(self.lifted([self.X])["sigma_tt"][0]),
                    residual=self.residual, tail=self.tail, iterations=self.iterations,
                    converged=self.converged, nu=self.problem.nu, x0=self.problem.x0,
                    A=self.problem.A, tau=self.problem.tau, outer=self.problem.outer,
                    slip=self.problem.slip,
                    slip_front_over_lg=self.slip_front_over_lg,
                    complete_slip=self.complete_slip)

    def to_si(self, sheet: Sheet) -> dict:
        """R [m], F [N], d [m] and the SI profile (:meth:`RadialProfile.to_si`)."""
        prof = self.profile(x_max=sheet.A)
        return dict(R=self.X * sheet.l_g, F=self.F * sheet.force_unit, d=self.delta * sheet.h,
                    profile=prof.to_si(sheet))
