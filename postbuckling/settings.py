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

__all__ = ["Settings", "DEFAULTS", "LIMITS", "INTEGERS", "HELP"]

#: (low, high) of every setting, both included; integers for the counts
LIMITS = {
    "n_in": (16, 160),        # a fourth-order pair: 4 boundary rows each, n - 4 interior
    "n_out": (8, 96),
    "n_theta": (1, 32),       # 1: axisymmetric
    "tol": (1e-14, 1e-4),
    "max_iter": (2, 50),
    "seed": (1e-4, 1.0),      # first wrinkle amplitude, in h
    "step": (1e-3, 10.0),     # arclength step, in the scaled norm (about d/h)
    "min_step": (1e-6, 1.0),
    "max_steps": (1, 10000),
    "circle": (0.2, 0.999),   # amplitude circle, as a fraction of the mean R
    "energy_tol": (1e-10, 1.0),   # |F~ - dE/d delta| / F~ of a converged step
    "tail_tol": (1e-12, 1.0),     # coefficient tails of a converged step
    "n_theta_max": (1, 32),   # adaptive resolution: the largest n_theta (None: n_theta)
    "n_in_max": (16, 160),    # ... and n_in (None: n_in)
}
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
    "circle": "amplitude circle as a fraction of the mean detachment radius",
    "energy_tol": "tolerance of the energy identity |F - dE/d delta| / F",
    "tail_tol": "tolerance of the radial and angular coefficient tails",
    "n_theta_max": "largest n_theta the branch may adapt to (default: n_theta, no adaptation)",
    "n_in_max": "largest n_in the branch may adapt to (default: n_in, no adaptation)",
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
    circle : float   the amplitude circle r = circle * mean R (fraction of R)
    energy_tol : float  a step is converged when |F~ - dE/d delta| / F~ <= energy_tol
    tail_tol : float    ... and its radial and angular coefficient tails are <= tail_tol
                        (postbuckling.indicators)
    n_theta_max, n_in_max : int or None  adaptive resolution: where a reported
                        wrinkled step misses a tolerance, the branch goes on on a
                        finer grid (n_theta + 2 for the angular tail, n_in and
                        n_out x 5/4 for the radial tail), up to these; None: the
                        starting value (no adaptation)
    dealias : bool      the angular Galerkin form with the 3/2 rule
                        (postbuckling.fvk.residual): the equations evaluated on
                        3/2 the angular points and projected on the n_theta
                        harmonics, so that the top harmonics carry no aliasing
                        (docs/postbuckling.md section 5); False: collocation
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
    circle: float = 0.9
    energy_tol: float = 1e-4
    tail_tol: float = 1e-4
    n_theta_max: int | None = None
    n_in_max: int | None = None
    dealias: bool = False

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
    def adapts(self) -> bool:
        """The grid may grow along the branch (a maximum above the start)."""
        return (self.n_theta_max or self.n_theta) > self.n_theta \
            or (self.n_in_max or self.n_in) > self.n_in

    @classmethod
    def from_dict(cls, d: dict) -> "Settings":
        """The settings of a :meth:`to_dict`; keys that are not settings are ignored."""
        names = set(cls._names())
        return cls(**{k: v for k, v in d.items() if k in names})


DEFAULTS = Settings()
