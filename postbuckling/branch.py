"""The results of :func:`postbuckling.follow`: frozen steps and a branch."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from basestates import Problem

from .indicators import Indicators
from .settings import Settings

__all__ = ["Step", "PathPoint", "Branch", "STEP_KEYS", "STORED_KEYS"]

#: the scalar fields of a Step, in file and JSON order
STEP_KEYS = ("d_over_h", "F_tilde", "F_axisymmetric", "amplitude_over_h",
             "peak_to_peak_over_h", "R_mean_over_lg", "R_min_over_lg", "R_max_over_lg",
             "energy", "iterations", "energy_gap", "radial_tail", "angular_tail",
             "converged", "wrinkled", "feasible", "stable", "sector_lowest", "sector_harmonic",
             "n_in", "n_out", "n_theta")
#: the scalar fields of a Step as stored (the mean of R is derived from R_over_lg)
STORED_KEYS = tuple(k for k in STEP_KEYS if k != "R_mean_over_lg")


def _frozen(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class Step:
    """One state of the branch at a requested lift.

    d_over_h : lift d / h;  F_tilde : indenter force F / (rho g h l_g^2)
    F_axisymmetric : the force of the axisymmetric state at the same lift
    amplitude_over_h : |cos(m theta) coefficient| of w / h on r = circle <R>
    peak_to_peak_over_h : max - min of w / h on that circle
    R_over_lg : the detachment line at the angular points (``theta``)
    R_min_over_lg, R_max_over_lg : its extremes over the sector (interpolated:
        a lobe's tip and trough lie at theta = 0, pi/m, off the points)
    energy : total potential energy in B h^2 / l_g^2
    iterations : Newton iterations
    energy_gap, radial_tail, angular_tail : the error indicators
        (postbuckling.indicators): |F~ - dE/d delta| / F~ and the largest
        coefficient tails of W and Phi
    converged : every indicator met its tolerance (Settings.energy_tol,
        tail_tol); Newton converged for every reported step (a lift that
        does not converge is not reported: the Branch's ``message`` says where
        the path stopped)
    wrinkled : on the wrinkled branch (False: axisymmetric)
    feasible : the contact conditions hold (postbuckling.contact)
    stable : stable inside the sector: every eigenvalue of the sector's
        stability pencil found nearest zero (every harmonic k m of the sector,
        fixed lift; postbuckling.sector) has a positive real part
    sector_lowest : the lowest of them (real part; its sign is ``stable``)
    sector_harmonic : k m, the dominant harmonic of W in that lowest mode
    n_in, n_out, n_theta : the grid of this state (it may grow along the
        branch: Settings.n_theta_max, n_in_max)
    q : the discrete unknowns (postbuckling.fvk.Discretisation.unpack, on
        that grid: ``Branch.grid(step)``)
    """

    d_over_h: float
    F_tilde: float
    F_axisymmetric: float
    amplitude_over_h: float
    peak_to_peak_over_h: float
    R_over_lg: np.ndarray
    theta: np.ndarray
    R_min_over_lg: float
    R_max_over_lg: float
    energy: float
    iterations: int
    energy_gap: float
    radial_tail: float
    angular_tail: float
    converged: bool
    wrinkled: bool
    feasible: bool
    stable: bool
    sector_lowest: float
    sector_harmonic: int
    n_in: int
    n_out: int
    n_theta: int
    q: np.ndarray = field(repr=False)

    def __post_init__(self):
        for name in ("R_over_lg", "theta", "q"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def R_mean_over_lg(self) -> float:
        """The angular mean of R (its coefficient c_0)."""
        return float(np.mean(self.R_over_lg))

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in STEP_KEYS}
        d["R_over_lg"] = [float(r) for r in self.R_over_lg]
        return d


@dataclass(frozen=True)
class PathPoint:
    """A converged point of the arclength path: lift, amplitude coordinate
    (the projection on the bifurcating mode, in h), unknowns and their grid."""

    delta: float
    epsilon: float
    q: np.ndarray = field(repr=False)
    n_in: int = 0
    n_out: int = 0
    n_theta: int = 0

    def __post_init__(self):
        object.__setattr__(self, "q", _frozen(self.q))


@dataclass(frozen=True)
class Branch:
    """A followed branch: axisymmetric up to d_w, then m-fold wrinkled.

    problem, m, settings : what was computed;  d_range : the requested lifts
    d_w_over_h : where the wrinkled branch leaves the axisymmetric one (None:
        no bifurcation of this m in the range)
    supercritical : the lift grows with the amplitude off the bifurcation
        (None when there is no bifurcation)
    pitchfork : the pitchfork coefficient kappa of delta - d_w = kappa eps^2
        off the bifurcation (eps: the amplitude coordinate, in h)
    amplitude_coefficient : C of a = C (d/h - d_w/h)^(1/2) at onset: the limit
        of a / (d/h - d_w/h)^(1/2), extrapolated from the two seed states
        (eps = seed, 2 seed) to eps = 0 (None unless supercritical)
    amplitude_exponent : p of a ~ (d/h - d_w/h)^p between the two seed states
        (1/2 for a generic supercritical pitchfork; None unless supercritical)
    steps : Step at each requested lift reached, in path order
    path : the arclength points of the wrinkled branch (for resume)
    complete : every requested lift was reached
    message : why the path stopped early ('' when complete)
    events : the folds and secondary bifurcations found on the wrinkled path
        (postbuckling.sector.Event, in path order); a fold ends the path
    bloch : the Bloch stability of every step (postbuckling.secondary.
        BranchStability), when it was computed (``follow --stability``); None
    """

    problem: Problem
    m: int
    settings: Settings
    d_range: tuple
    d_w_over_h: float | None
    supercritical: bool | None
    pitchfork: float | None
    amplitude_coefficient: float | None
    amplitude_exponent: float | None
    steps: tuple
    path: tuple = ()
    complete: bool = True
    message: str = ""
    events: tuple = ()
    bloch: object = None

    @property
    def converged(self) -> bool:
        """Complete, and every step converged (its indicators within the
        Settings' tolerances) and feasible (the contact conditions hold)."""
        return self.complete and all(s.converged and s.feasible for s in self.steps)

    def unresolved(self) -> list:
        """The steps whose indicators missed their tolerance:
        [(d_over_h, [(indicator, value, tolerance, remedy), ...]), ...]."""
        out = []
        for s in self.steps:
            failed = Indicators(s.energy_gap, s.radial_tail, s.angular_tail).failed(self.settings)
            if failed:
                out.append((s.d_over_h, failed))
        return out

    def grid(self, point):
        """The Discretisation of a Step or PathPoint of this branch (its own grid)."""
        from .fvk import Discretisation
        return Discretisation(self.problem, self.m, point.n_in, point.n_out, point.n_theta,
                              self.settings.dealias)

    def column(self, key: str) -> np.ndarray:
        return np.array([getattr(s, key) for s in self.steps], dtype=float)

    def to_dict(self) -> dict:
        return {"m": self.m, "d_w_over_h": self.d_w_over_h,
                "supercritical": self.supercritical, "pitchfork": self.pitchfork,
                "amplitude_coefficient": self.amplitude_coefficient,
                "amplitude_exponent": self.amplitude_exponent,
                "converged": self.converged, "complete": self.complete,
                "message": self.message,
                "events": [e.to_dict() for e in self.events],
                # what "converged" of a step means: its indicators within these
                "tolerances": {"energy_gap": self.settings.energy_tol,
                               "radial_tail": self.settings.tail_tol,
                               "angular_tail": self.settings.tail_tol},
                "steps": [s.to_dict() for s in self.steps]}
