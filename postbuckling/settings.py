"""How a postbuckling branch is computed: one frozen :class:`Settings`.

Every default and every limit of the 2-D solver lives here: the resolution
(Chebyshev points on the lifted and on the flat patch, angular points), the
Newton tolerance, the branch-switching amplitude, the arclength step control
and the circle on which the wrinkle amplitude is measured.  The defaults were
chosen by the convergence study of docs/postbuckling.md section 5.  The
fields are checked by the toolkit's one rule set
(:class:`harness.settings.ValidatedSettings`, from :data:`LIMITS`,
:data:`INTEGERS` and :data:`HELP`); numpy scalars are stored as int / float.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from harness.settings import ValidatedSettings

__all__ = ["Settings", "DEFAULTS", "LIMITS", "INTEGERS", "HELP", "CEILINGS"]

#: (low, high) of every setting, both included; integers for the counts
LIMITS = {
    "n_in": (16, 160),        # a fourth-order pair: 4 boundary rows each, n - 4 interior
    "n_out": (8, 96),
    "n_theta": (1, 64),       # 1: axisymmetric
    "tol": (1e-14, 1e-4),
    "max_iter": (2, 50),
    "seed": (1e-4, 1.0),      # first wrinkle amplitude, in h
    "step": (1e-3, 10.0),     # arclength step, in the scaled norm (about d/h)
    "min_step": (1e-6, 1.0),
    "max_steps": (1, 10000),
    "state_weight": (0.0, 10.0),  # the scaled state's weight in the arclength (0: none)
    "circle": (0.2, 0.999),   # amplitude circle, as a fraction of the mean R
    "energy_tol": (1e-10, 1.0),   # |F~ - dE/d delta| / F~ of a converged step
    "tail_tol": (1e-12, 1.0),     # coefficient tails of a converged step
    "n_theta_max": (1, 64),   # adaptive resolution: the largest n_theta (None: CEILINGS)
    "n_in_max": (16, 160),    # ... and n_in
}
#: the largest grid a branch adapts to when Settings.n_theta_max, n_in_max are
#: None (each at least the start): meant for the m = 7 branch of the Fig. 2
#: sheet to d/h = 30, 1.85 d_w, whose energy identity needs n_theta > 24 past
#: d/h = 27, > 32 past 28.5, 38 at 29 and more than 48 at 30 (2.6e-5 on (96,
#: 36, 56) against 1.4e-3 on (128, 57, 40); docs/postbuckling.md section 5)
CEILINGS = {"n_theta_max": 60, "n_in_max": 128}
#: the counts (int or numpy integer); the others are finite numbers
INTEGERS = frozenset(("n_in", "n_out", "n_theta", "max_iter", "max_steps", "n_theta_max",
                      "n_in_max"))
#: what each setting is (in the refusals and the command line's help)
HELP = {
    "n_in": "Chebyshev points on the lifted patch",
    "n_out": "Chebyshev points on the flat contact patch",
    "n_theta": "angular points on the sector",
    "tol": "Newton tolerance",
    "max_iter": "Newton iterations per step",
    "seed": "first wrinkle amplitude in h",
    "step": "largest arclength step",
    "min_step": "smallest arclength step",
    "max_steps": "arclength steps",
    "state_weight": ("weight of the state (scaled by each field's size) in the arclength, "
                     "beside the lift and the amplitude (0: those two alone)"),
    "circle": "amplitude circle as a fraction of the mean detachment radius",
    "energy_tol": "tolerance of the energy identity |F - dE/d delta| / F",
    "tail_tol": "tolerance of the radial and angular coefficient tails",
    "n_theta_max": (f"largest n_theta the branch may adapt to (default: the larger of "
                    f"{CEILINGS['n_theta_max']} and n_theta; n_theta: a fixed grid)"),
    "n_in_max": (f"largest n_in the branch may adapt to (default: the larger of "
                 f"{CEILINGS['n_in_max']} and n_in; n_in: a fixed grid)"),
    "dealias": "the angular Galerkin form with the 3/2 rule instead of collocation",
}


@dataclass(frozen=True)
class Settings(ValidatedSettings):
    """Resolution and continuation controls of :func:`postbuckling.follow`.

    Parameters
    ----------
    n_in : int       Chebyshev points on the lifted patch x0 < x < R(theta)
    n_out : int      Chebyshev points on the flat patch R(theta) < x < A
    n_theta : int    angular points on the sector (harmonics 0, m, ..., (n_theta-1) m)
    tol : float      Newton's tolerance on the update, relative to each field's size
    max_iter : int   Newton iterations before a step is refused (then halved)
    seed : float     wrinkle amplitude (in h) of the first state off the bifurcation
    step : float     largest arclength step (scaled unknowns, about one d/h)
    min_step : float the step below which the path is given up (not converged)
    max_steps : int  arclength steps before the path is given up
    state_weight : float  the arclength's metric: (delta, eps) and theta times
                     the state, each field scaled by its size (pathfollow.Projection);
                     theta = 0: (delta, eps) alone, which cannot turn at a fold
                     whose mode eps does not see
    circle : float   the amplitude circle r = circle * mean R (fraction of R)
    energy_tol : float  a step is converged when |F~ - dE/d delta| / F~ <= energy_tol
    tail_tol : float    ... and its radial and angular coefficient tails are <= tail_tol
                        (postbuckling.indicators)
    n_theta_max, n_in_max : int or None  adaptive resolution: where a reported
                        wrinkled step misses a tolerance, the branch goes on on a
                        finer grid (postbuckling.continuation: n_theta and n_in
                        from the decay of the coefficients), up to these; None:
                        the larger of CEILINGS and the start; the start itself:
                        a fixed grid (:meth:`fixed`)
    dealias : bool      the angular Galerkin form with the 3/2 rule (the
                        default; postbuckling.fvk.residual): the equations
                        evaluated on 3/2 the angular points and projected on
                        the n_theta harmonics, so that the top harmonics carry
                        no aliasing (docs/postbuckling.md section 5); False:
                        collocation
    """

    n_in: int = 64
    n_out: int = 24
    n_theta: int = 6
    tol: float = 1e-10
    max_iter: int = 10
    seed: float = 0.05
    step: float = 1.0
    min_step: float = 1e-3
    max_steps: int = 400
    state_weight: float = 0.25
    circle: float = 0.9
    energy_tol: float = 1e-4
    tail_tol: float = 1e-4
    n_theta_max: int | None = None
    n_in_max: int | None = None
    dealias: bool = True

    LIMITS = LIMITS
    INTEGERS = INTEGERS
    HELP = HELP

    def _check_rules(self) -> None:
        if not isinstance(self.dealias, (bool, np.bool_)):
            raise ValueError(f"dealias = {self.dealias!r}: must be True or False "
                             f"({HELP['dealias']})")
        self._set("dealias", bool(self.dealias))
        if self.min_step > self.step:
            raise ValueError(f"min_step = {self.min_step:g} exceeds step = {self.step:g}")
        for name, start in (("n_theta_max", "n_theta"), ("n_in_max", "n_in")):
            value = getattr(self, name)
            if value is not None and value < getattr(self, start):
                raise ValueError(f"{name} = {value} is below {start} = "
                                 f"{getattr(self, start)}: the largest grid the branch "
                                 f"may adapt to starts at {start}")

    @property
    def largest_n_theta(self) -> int:
        """The largest n_theta of the branch (n_theta_max, or its default)."""
        if self.n_theta_max is not None:
            return self.n_theta_max
        return max(self.n_theta, CEILINGS["n_theta_max"])

    @property
    def largest_n_in(self) -> int:
        """The largest n_in of the branch (n_in_max, or its default)."""
        if self.n_in_max is not None:
            return self.n_in_max
        return max(self.n_in, CEILINGS["n_in_max"])

    @property
    def adapts(self) -> bool:
        """The grid may grow along the branch (a largest grid above the start)."""
        return self.largest_n_theta > self.n_theta or self.largest_n_in > self.n_in

    def fixed(self) -> "Settings":
        """The same settings on a fixed grid (the largest grid the start)."""
        return self.with_(n_theta_max=self.n_theta, n_in_max=self.n_in)

    @classmethod
    def from_dict(cls, d: dict) -> "Settings":
        """The settings of a :meth:`to_dict`; keys that are not settings are ignored."""
        names = set(cls._names())
        return cls(**{k: v for k, v in d.items() if k in names})


DEFAULTS = Settings()
