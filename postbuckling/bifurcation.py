"""Where the m-fold wrinkled branch leaves the axisymmetric one.

On the axisymmetric branch the Jacobian maps each angular harmonic into
itself; restricted to harmonic 1 of the sector (cos(m theta) in the full
disk) it is the discrete m-mode operator of the fully coupled linearisation
(docs/derivation.md section 4; f''(X) free <-> the contact line moving).
The bifurcation is the lift where that restriction J_1 is singular.  It is
located as the root of the bordered test function

    [J_1  b] [v]   [0]
    [c^T  0] [g] = [1],      g(delta) = 0  <=>  J_1 singular,

with b, c the left and right singular vectors of J_1's smallest singular
value near the root (smooth in delta there, unlike the eigenvalues of a
collocation matrix with boundary rows; over a wide bracket it has poles, so
the bracket is first narrowed by bisection on the sign of det J_1), and v is
the null vector that seeds the wrinkled branch.  docs/postbuckling.md section 4.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from harness.blas import single_threaded
from pathfollow import bracketed_root, narrow

from .axisymmetric import axisymmetric_branch, spread
from .fvk import Discretisation, harmonic_rows, jacobian

__all__ = ["restricted_jacobian", "harmonic_columns", "Border", "Bifurcation",
           "locate"]


def harmonic_columns(disc: Discretisation, k: int = 1) -> np.ndarray:
    """Columns that spread one radial profile per unknown block (and one R
    amplitude) on cos(k m theta) at the angular points."""
    c = np.cos(k * disc.basis.phi)
    blocks = [np.kron(np.eye(n), c[:, None]) for n in (disc.n_in, disc.n_in, disc.n_out)]
    blocks.append(c[:, None])
    return sla.block_diag(*blocks)


def restricted_jacobian(disc: Discretisation, q_axi, delta: float, k: int = 1):
    """J restricted to harmonic k at an axisymmetric state of ``disc``'s grid."""
    E = harmonic_columns(disc, k)
    return harmonic_rows(disc, jacobian(disc, q_axi, delta) @ E, k)


@dataclass(frozen=True)
class Border:
    """The bordering vectors of the test function g: b, c the left and right
    singular vectors of J_1's smallest singular value at one lift."""

    b: np.ndarray
    c: np.ndarray

    @classmethod
    def of(cls, J1):
        u, _, vt = np.linalg.svd(J1)
        return cls(u[:, -1], vt[-1])

    def solve(self, J1):
        n = J1.shape[0]
        K = np.block([[J1, self.b[:, None]], [self.c[None, :], np.zeros((1, 1))]])
        z = np.linalg.solve(K, np.append(np.zeros(n), 1.0))
        return z[-1], z[:-1]


@dataclass(frozen=True)
class Bifurcation:
    """delta_b: the lift of the bifurcation; q: the axisymmetric state there
    (on the 2-D grid); mode: the null vector of J_1 (radial profiles of W,
    Phi_in, Phi_out and the R amplitude), normalised to max |W| = 1."""

    delta: float
    q: np.ndarray
    mode: np.ndarray
    axisymmetric: object
    disc: Discretisation

    def deflection_mode(self) -> tuple:
        """(x, f): the mode's deflection at fixed x (Eulerian), on the lifted
        patch's nodes.  The unknowns live at fixed s, so moving the contact
        line by dR also moves every node: f = dW|_s - W0_x (x - x0)/(X - x0) dR
        (the eigenfunction f of stability's m-mode operator)."""
        one = self.disc.with_theta(1)
        f0 = one.unpack(self.axisymmetric.q)
        inner, _ = one.patches(f0.R)
        x = inner.x[:, 0]
        W0x = inner.dx(f0.W)[:, 0]
        n = self.disc.n_in
        f = self.mode[:n] - W0x * (x - x[0]) / (x[-1] - x[0]) * self.mode[-1]
        return x, f


#: the det-sign bisection narrows the bracket to this relative width before
#: the bordered test function takes over (its border is taken there)
NARROW = 1e-3


@single_threaded
def locate(disc: Discretisation, bracket, axi_start=None, xtol: float = 1e-9):
    """The bifurcation in ``bracket`` = (delta_lo, delta_hi).

    det J_1 must change sign over the bracket (else ValueError).  Bisection
    on that sign narrows the bracket to the relative width NARROW; there the
    bordered test function g (border: the singular vectors of J_1 at the
    narrowed bracket's middle, nearly the null vectors) is smooth and Brent's
    method converges it (``pathfollow.narrow`` then
    ``pathfollow.bracketed_root``).  The root is accepted only where g
    vanishes there, |g| below 1e-3 of its values at the bracket's ends (a
    pole of g, where it also changes sign, is refused: RuntimeError).
    """
    one, two = disc.with_theta(1), disc.with_theta(2)
    lo, hi = (float(b) for b in bracket)
    start = axisymmetric_branch(one, [lo], start=axi_start)[0]
    states = {}

    def state(delta):
        if delta not in states:
            states[delta] = axisymmetric_branch(one, [delta], start=start)[0]
        return states[delta]

    def J1(delta):
        return restricted_jacobian(two, spread(two, state(delta).q), delta)

    def sign(delta):
        return np.linalg.slogdet(J1(delta))[0]

    try:
        lo, hi = narrow(sign, lo, hi, NARROW * hi)
    except ValueError:
        raise ValueError(f"no bifurcation of m = {disc.m} between d/h = {lo:g} and {hi:g} "
                         "(det J_1 keeps its sign)") from None
    border = Border.of(J1(0.5 * (lo + hi)))
    try:
        found = bracketed_root(lambda d: border.solve(J1(d)), lo, hi, xtol=xtol, rtol=1e-13,
                               value=lambda gv: gv[0])
    except ValueError:
        raise RuntimeError(f"m = {disc.m}: det J_1 changes sign in d/h = [{lo:.6g}, {hi:.6g}] "
                           "but the bordered test function does not (a double root?)") from None
    root = found.x
    g_root, v = found.at_root
    ends = max(abs(found.values[lo][0]), abs(found.values[hi][0]))
    if not abs(g_root) <= 1e-3 * ends:
        raise RuntimeError(f"m = {disc.m}: the bordered test function changes sign at d/h = "
                           f"{root:.8g} without vanishing there (|g| = {abs(g_root):.2e}, "
                           f"{ends:.2e} at the bracket's ends): a pole, not a bifurcation")
    n_w = disc.n_in
    v = v / v[:n_w][np.argmax(np.abs(v[:n_w]))]
    s = state(root)
    return Bifurcation(root, spread(disc, s.q), v, s, disc)
