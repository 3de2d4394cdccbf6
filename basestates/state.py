"""The base-state result: the whole radial profile of the lifted sheet."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import chebyshev as cheb
from . import contact
from .sheet import Problem, Sheet

__all__ = ["BaseState", "TAIL_TOL"]

#: Chebyshev coefficient tail above which a state is flagged unresolved.
TAIL_TOL = 1e-7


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
    W, Psi : ndarray        values on the N Chebyshev nodes of [x0, X]
    residual : float        inf-norm of the collocation residual over max(1, |u|)
    iterations : int        Newton iterations used
    tail : float            Chebyshev coefficient tail of W and Psi (relative)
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

    @property
    def converged(self) -> bool:
        """Both fields resolved (tail < TAIL_TOL) and finite.

        Newton convergence itself is not in question: a state exists only if
        its Newton iteration converged (else NewtonError).  The residual is
        reported, not tested: its rounding floor grows like N^4 with the
        third-derivative rows, so a fixed bound would reject good states."""
        return bool(self.tail < TAIL_TOL and math.isfinite(self.X) and math.isfinite(self.F))

    @property
    def x(self) -> np.ndarray:
        """The Chebyshev nodes in x = r / l_g."""
        return cheb.to_interval(cheb.nodes(self.N), self.problem.x0, self.X)

    @property
    def vector(self) -> np.ndarray:
        """Newton unknowns (W, Psi, F, X), the seed of a continuation step."""
        return np.concatenate([self.W, self.Psi, [self.F, self.X]])

    def lifted(self, x) -> dict:
        """W, W', W'', Psi, Psi', sigma_rr, sigma_tt at points x in [x0, X]."""
        x = np.asarray(x, dtype=float)
        if np.any(x < self.problem.x0 - 1e-12) or np.any(x > self.X + 1e-12):
            raise ValueError("lifted(x) takes x in [x0, X]; use profile() for the contact region")
        s = 2.0 * (x - self.problem.x0) / (self.X - self.problem.x0) - 1.0
        E = cheb.interp(self.N, s)
        c = 2.0 / (self.X - self.problem.x0)
        D1, D2 = cheb.diff(self.N, 1), cheb.diff(self.N, 2)
        Psi = E @ self.Psi
        dPsi = c * (E @ (D1 @ self.Psi))
        return dict(x=x, W=E @ self.W, slope=c * (E @ (D1 @ self.W)),
                    curvature=c * c * (E @ (D2 @ self.W)), Psi=Psi, dPsi=dPsi,
                    sigma_rr=Psi / x, sigma_tt=dPsi)

    @property
    def sigma_rr_X(self) -> float:
        """Radial stress at the detachment line, Psi(X) / X."""
        return float(self.Psi[-1] / self.X)

    def profile(self, n_lifted: int = 201, n_contact: int = 201, x_max: float | None = None) -> dict:
        """The radial profile from the indenter edge to the sheet edge.

        Returns a dict of arrays: x, W, slope, curvature, sigma_rr, sigma_tt,
        u_r (= u_r l_g / h^2) and ``region`` (0 lifted, 1 contact).  With
        A = inf the contact region is drawn to ``x_max`` (default 4 X).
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
        out["region"] = region
        return out

    def summary(self) -> dict:
        """Scalars of the state (dimensionless), JSON-ready."""
        return dict(delta=self.delta, R_over_lg=self.X, F_tilde=self.F, N=self.N,
                    sigma_rr_R=self.sigma_rr_X, sigma_tt_R=float(self.lifted([self.X])["sigma_tt"][0]),
                    residual=self.residual, tail=self.tail, iterations=self.iterations,
                    converged=self.converged, nu=self.problem.nu, x0=self.problem.x0,
                    A=self.problem.A, tau=self.problem.tau, outer=self.problem.outer)

    def to_si(self, sheet: Sheet) -> dict:
        """R [m], F [N], d [m] and the SI profile (stresses in Pa, lengths in m)."""
        prof = self.profile(x_max=sheet.A)
        lg, h = sheet.l_g, sheet.h
        si = dict(r=prof["x"] * lg, w=prof["W"] * h, slope=prof["slope"] * h / lg,
                  curvature=prof["curvature"] * h / lg ** 2,
                  sigma_rr=prof["sigma_rr"] * sheet.stress_unit,
                  sigma_tt=prof["sigma_tt"] * sheet.stress_unit,
                  u_r=prof["u_r"] * h ** 2 / lg, region=prof["region"])
        return dict(R=self.X * lg, F=self.F * sheet.force_unit, d=self.delta * h, profile=si)
