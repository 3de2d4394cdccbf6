"""Stability inside the sector: folds and secondary bifurcations of the branch.

The Jacobian J = G_q at fixed lift holds every harmonic of the sector
(0, m, 2m, ..., (n_theta - 1) m), not only m.  Along the wrinkled branch it
is singular exactly where the branch has a fold in delta (a limit point) or
meets another branch (a secondary bifurcation, e.g. the 2m harmonic of a
5-fold state); between such points det J keeps its sign.  So

* the test function g = sign(det J) |det J|^(1/n) (continuous, zero where J
  is singular; n the number of unknowns) is watched along the path, and a
  sign change is located on the step by Brent's method (a
  ``pathfollow.SignChange`` event);
* a fold and a branch point are told apart by the bordered Jacobian of the
  arclength step, K = [[J, G_delta], [t_q, t_delta]] with t the step's unit
  chord: K is regular at a fold (det K keeps its sign across it) and
  singular at a branch point (det K changes sign too);
* the harmonic of the event is the dominant cos(k m theta) of W in the null
  vector of J there (inverse iteration with J's LU factors);
* the parity of the unstable directions: a state whose det J has the sign of
  the stable branch just past a supercritical bifurcation has an even number
  of them (``stable`` True); each event flips it.  A parity, not a count:
  two eigenvalues crossing at once leave it unchanged.

docs/postbuckling.md section 6.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pathfollow import Factors

from .fvk import Discretisation, jacobian

__all__ = ["Event", "det_test", "null_wavenumber", "bordered_sign", "EVENT_KINDS"]

EVENT_KINDS = ("fold", "bifurcation")


@dataclass(frozen=True)
class Event:
    """A singular point of the sector Jacobian on the branch.

    kind : 'fold' (the branch turns back in d) or 'bifurcation' (another
        branch crosses: a secondary bifurcation inside the sector)
    d_over_h, epsilon : where (the lift and the amplitude coordinate, in h)
    wavenumber : k m, the dominant angular wavenumber of the null vector's W
    resolved : the state there met the indicators' tolerances
        (postbuckling.indicators); if not, where the event lies is not converged
    """

    kind: str
    d_over_h: float
    epsilon: float
    wavenumber: int
    resolved: bool

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"Event.kind = {self.kind!r}: one of {EVENT_KINDS}")

    def describe(self, m: int) -> str:
        what = ("a fold: the m-fold branch turns back in d, so under the imposed lift the "
                "sheet snaps beyond it" if self.kind == "fold" else
                "a secondary bifurcation inside the sector")
        where = ("" if self.resolved else "; at an unresolved state, so its lift is not "
                 "converged: raise --n-theta and --n-in")
        return (f"{what} at d/h = {self.d_over_h:.6g} (amplitude coordinate "
                f"{self.epsilon:.4g} h; the null vector's W is dominated by the "
                f"{self.wavenumber}-fold harmonic, m = {m}{where})")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "d_over_h": self.d_over_h, "epsilon": self.epsilon,
                "wavenumber": self.wavenumber, "resolved": self.resolved}


def det_test(J) -> float:
    """g = sign(det J) |det J|^(1/n): continuous in the state, zero where J is
    singular (slogdet: no overflow)."""
    sign, logdet = np.linalg.slogdet(J)
    return float(sign * np.exp(logdet / J.shape[0])) if sign != 0 else 0.0


def bordered_sign(J, dp, row_q, row_p: float) -> float:
    """The sign of det [[J, G_delta], [row_q, row_p]] (the arclength step's
    bordered Jacobian): it changes across a branch point, not across a fold."""
    K = np.block([[J, np.asarray(dp)[:, None]], [np.asarray(row_q)[None, :],
                                                 np.array([[row_p]])]])
    return float(np.linalg.slogdet(K)[0])


def null_wavenumber(disc: Discretisation, q, delta: float, sweeps: int = 3) -> int:
    """k m of the dominant cos(k m theta) of W in the null vector of J at
    (q, delta): inverse iteration from a vector with every harmonic."""
    factors = Factors.of(jacobian(disc, q, delta))
    rng = np.random.default_rng(0)
    v = rng.standard_normal(disc.size)
    for _ in range(sweeps):
        v = factors.solve(v)
        v /= np.abs(v).max()
    W = disc.unpack(v).W
    c = np.abs(W @ disc.basis.to_coefficients.T).max(axis=0)
    return int(disc.basis.wavenumbers[int(np.argmax(c))])
