"""The load-multiplier form: bending = Lambda x stress terms."""
from __future__ import annotations

import numpy as np

from . import eigen
from .operator import assemble
from .spectrum import MODE_TAIL_TOL

__all__ = ["load_multiplier"]


def _nowhere_compressive(P, profile) -> bool:
    """Both base stresses >= 0 at every collocation point: the stress operator
    is then negative semi-definite and no positive Lambda exists."""
    fld = profile.sample(P.grid.xp)
    return bool(np.all(fld["sigma_rr"] >= 0) and np.all(fld["sigma_tt"] >= 0))


def load_multiplier(profile, m: int, model: str = "paper", backend: str = "dense",
                    N: int = 24) -> float:
    """Smallest positive Lambda with  L_m^2 f = Lambda [sigma_rr f'' + sigma_tt (f'/x - m^2 f/x^2)].

    f is clamped (f = f' = 0) at both ends of the profile, or regular at the
    centre when the profile starts at x = 0 (a disk).  For a clamped disk of
    radius 1 under sigma_rr = sigma_tt = -1 this is j_{m+1,1}^2.

    The bending operator is invertible, so the pencil is solved for
    theta = 1 / Lambda: the stress operator may be singular (where the stress
    vanishes), and its infinite Lambda become theta = 0, never the answer.
    A Lambda is accepted only if its eigenfunction is resolved on the grid
    (Chebyshev tail below MODE_TAIL_TOL, as for lambda_min): the spurious,
    grid-dependent multipliers of a field that is (nearly) nowhere
    compressive are refused the same way on every backend.

    Parameters
    ----------
    profile : Profile or basestates.BaseState
    m : int >= 0;  model : 'paper' or 'coupled';  backend : 'dense', 'sparse', 'slepc'
    N : Chebyshev points (a disk uses 2N on [-X, X])

    Raises
    ------
    ValueError
        No resolved positive multiplier (the field does not buckle this mode).
    """
    P = assemble(profile, m, model=model, N=N, load_multiplier=True)
    refusal = ValueError(f"mode m = {m}: no positive load multiplier (the stress field is "
                         "nowhere compressive enough to buckle this mode)")
    if _nowhere_compressive(P, profile):
        raise refusal
    if backend == "dense":
        spec = eigen.solve(P.rhs, P.lhs, backend="dense")
        theta = spec.values
        keep = (np.abs(theta.imag) <= 1e-8 * np.abs(theta)) & (theta.real > 0)
        lam, vecs = 1.0 / theta[keep].real, spec.vectors[:, keep]
    else:   # shift-invert about 0 on (lhs, rhs): infinite Lambda map to 0
        spec = eigen.solve(P.lhs, P.rhs, backend=backend, k=10, target=0.0)
        keep = (np.abs(spec.values.imag) <= 1e-8 * np.abs(spec.values)) & (spec.values.real > 0)
        lam, vecs = spec.values[keep].real, spec.vectors[:, keep]
    for i in np.argsort(lam):
        if P.tail(vecs[:, i]) < MODE_TAIL_TOL:
            return float(lam[i])
    raise refusal
