"""Manufactured 2-D states for the postbuckling tests: fields with a known
Chebyshev x cosine content."""
import numpy as np
from numpy.polynomial import chebyshev as C

from basestates import chebyshev
from postbuckling.fvk import Fields


def manufactured(disc, radial: float, angular: float, scale=(1.0, 2.0, 3.0), R=12.0):
    """The unknowns of ``disc`` whose fields have the coefficients
    c_jk = s radial^j angular^k (Chebyshev row j, harmonic k), s each field's
    scale (W, Phi_in, Phi_out); R(theta) = R."""
    def field(n, s):
        j, k = np.arange(n)[:, None], np.arange(disc.n_theta)[None, :]
        c = s * radial ** j * angular ** k
        V = C.chebvander(chebyshev.nodes(n), n - 1)
        return V @ c @ np.linalg.inv(disc.basis.to_coefficients).T
    i, o = disc.n_in, disc.n_out
    return disc.pack(Fields(field(i, scale[0]), field(i, scale[1]), field(o, scale[2]),
                            np.full(disc.n_theta, R)))
