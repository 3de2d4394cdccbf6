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
value at a nearby lift (smooth in delta, unlike the eigenvalues of a
collocation matrix with boundary rows), and v is the null vector that seeds
the wrinkled branch.  docs/postbuckling.md section 4.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from basestates.blas import single_threaded
import scipy.linalg as sla
from scipy.optimize import brentq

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
        one = Discretisation(self.disc.problem, self.disc.m, self.disc.n_in,
                             self.disc.n_out, 1)
        f0 = one.unpack(self.axisymmetric.q)
        inner, _ = one.patches(f0.R)
        x = inner.x[:, 0]
        W0x = inner.dx(f0.W)[:, 0]
        n = self.disc.n_in
        f = self.mode[:n] - W0x * (x - x[0]) / (x[-1] - x[0]) * self.mode[-1]
        return x, f


@single_threaded
def locate(disc: Discretisation, bracket, axi_start=None, xtol: float = 1e-9):
    """The bifurcation in ``bracket`` = (delta_lo, delta_hi): g changes sign."""
    one = Discretisation(disc.problem, disc.m, disc.n_in, disc.n_out, 1)
    two = Discretisation(disc.problem, disc.m, disc.n_in, disc.n_out, 2)
    lo, hi = bracket
    s_lo, s_hi = axisymmetric_branch(one, [lo, hi], start=axi_start)
    J_lo = restricted_jacobian(two, spread(two, s_lo.q), lo)
    border = Border.of(J_lo)
    cache = {}

    def g(delta):
        if delta not in cache:
            start = s_lo if delta >= s_lo.delta else None
            s = axisymmetric_branch(one, [delta], start=start)[0]
            J1 = restricted_jacobian(two, spread(two, s.q), delta)
            cache[delta] = (border.solve(J1), s)
        return cache[delta][0][0]

    g_lo, g_hi = g(lo), g(hi)
    if np.sign(g_lo) == np.sign(g_hi):
        raise ValueError(f"no bifurcation of m = {disc.m} between d/h = {lo:g} and {hi:g}")
    root = brentq(g, lo, hi, xtol=xtol, rtol=1e-13)
    (_, v), s = cache[root] if root in cache else (None, None)
    if v is None:
        g(root)
        (_, v), s = cache[root]
    n_w = disc.n_in
    v = v / v[:n_w][np.argmax(np.abs(v[:n_w]))]
    return Bifurcation(root, spread(disc, s.q), v, s, disc)
