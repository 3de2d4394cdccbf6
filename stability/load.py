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
    mu = 1 / Lambda: the stress operator may be singular (where the stress
    vanishes), and its infinite Lambda become mu = 0, never the answer.

    Parameters
    ----------
    profile : Profile or basestates.BaseState
    m : int >= 0;  model : 'paper' or 'coupled';  backend : 'dense', 'sparse', 'slepc'
    N : Chebyshev points (a disk uses 2N on [-X, X])
    """
    P = assemble(profile, m, model=model, N=N, load_multiplier=True)
    spec = eigen.solve(P.B, P.A, backend=backend, k=8, target=0.0) if backend == "dense" \
        else eigen.solve(P.B, P.A, backend=backend, k=8, target=1e3 * np.abs(P.B).max())
    mu = spec.values
    mu = mu[(np.abs(mu.imag) <= 1e-8 * np.abs(mu)) & (mu.real > 0)].real
    if mu.size == 0:
        raise ValueError(f"mode m = {m}: no positive load multiplier (the stress field is "
                         "nowhere compressive enough to buckle this mode)")
    return float(1.0 / mu.max())
