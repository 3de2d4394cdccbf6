"""The load-multiplier form: bending = Lambda x stress terms."""
from __future__ import annotations

import numpy as np

from . import eigen
from .operator import assemble

__all__ = ["load_multiplier"]


def load_multiplier(profile, m: int, model: str = "paper", backend: str = "dense",
                    N: int = 24) -> float:
    """Smallest positive Lambda with  L_m^2 f = Lambda [sigma_rr f'' + sigma_tt (f'/x - m^2 f/x^2)].

    f is clamped (f = f' = 0) at both ends of the profile, or regular at the
    centre when the profile starts at x = 0 (a disk).  For a clamped disk of
    radius 1 under sigma_rr = sigma_tt = -1 this is j_{m+1,1}^2.

    The bending operator is invertible, so the pencil is solved for
    theta = 1 / Lambda: the stress operator may be singular (where the stress
    vanishes), and its infinite Lambda become theta = 0, never the answer.

    Parameters
    ----------
    profile : Profile or basestates.BaseState
    m : int >= 0;  model : 'paper' or 'coupled';  backend : 'dense', 'sparse', 'slepc'
    N : Chebyshev points (a disk uses 2N on [-X, X])
    """
    P = assemble(profile, m, model=model, N=N, load_multiplier=True)
    if backend == "dense":
        theta = eigen.solve(P.rhs, P.lhs, backend="dense").values
        theta = theta[(np.abs(theta.imag) <= 1e-8 * np.abs(theta)) & (theta.real > 0)].real
        lam = 1.0 / theta if theta.size else theta
    else:   # shift-invert about 0 on (lhs, rhs): infinite Lambda map to 0
        lam = eigen.solve(P.lhs, P.rhs, backend=backend, k=10, target=0.0).values
        lam = lam[(np.abs(lam.imag) <= 1e-8 * np.abs(lam)) & (lam.real > 0)].real
    if lam.size == 0:
        raise ValueError(f"mode m = {m}: no positive load multiplier (the stress field is "
                         "nowhere compressive enough to buckle this mode)")
    return float(lam.min())
