"""A radial Chebyshev patch between two curves, times the angular basis.

The patch x_a(theta) < x < x_b(theta) is mapped to the square
-1 <= s <= 1 by

    x = x_a + l (1 + s) / 2,   l = x_b - x_a,

so a free boundary (the detachment line R(theta)) is a coordinate line and
fields stay smooth on each patch.  The polar derivatives at fixed theta and
fixed x follow from the chain rule (docs/postbuckling.md section 2):

    d/dx|theta = alpha d/ds,                    alpha = 2 / l,
    d/dtheta|x = d/dtheta|s - beta d/ds,        beta = (2 x_a' + l' (1 + s)) / l.

Every operator acts on arrays of shape (n_s, n_theta, *batch), so the same
function gives a residual (one state) and a Jacobian (the identity as batch);
nothing is assembled twice.  Fields are even in theta unless an operator says
otherwise.  Complex values are allowed throughout (complex-step derivatives
with respect to the boundary curves), and so are :class:`~postbuckling.dual.Dual`
fields and curves (the linearisation in Bloch waves, whose angular
derivative is a :class:`~postbuckling.dual.Pair`: the state's on the value,
the wave's on the changes).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from basestates import chebyshev

from .dual import Dual, act

__all__ = ["Patch", "along_s", "along_theta"]


def _s(D, u):
    return np.tensordot(D, u, axes=(1, 0))


def _theta(D, u):
    # one matrix product per radial row, each contiguous: (n_s, t, *batch) in
    # and out, without the transposed copy that tensordot over axis 1 makes
    if u.ndim == 2:
        return u @ D.T
    out = np.matmul(D, u.reshape(u.shape[:2] + (-1,)))
    return out.reshape((u.shape[0], D.shape[0]) + u.shape[2:])


def along_s(D, u):
    """D applied along the first (s) axis of u (an array or a Dual)."""
    return act(D, u, _s)


def along_theta(D, u):
    """D applied along the second (theta) axis of u (an array or a Dual)."""
    return act(D, u, _theta)


@dataclass(frozen=True, eq=False)
class Patch:
    """Chebyshev points in s times the angular points of ``basis``.

    Parameters
    ----------
    n : int            Chebyshev points of the second kind in s
    basis : Sector     the angular basis (``points``, ``d_even``, ``d_odd``)
    x_a, x_b : arrays  the inner and outer curves at the angular points
    """

    n: int
    basis: object
    x_a: np.ndarray
    x_b: np.ndarray

    @cached_property
    def s(self) -> np.ndarray:
        return chebyshev.nodes(self.n)

    @cached_property
    def _ds(self) -> np.ndarray:
        return chebyshev.diff(self.n)

    @cached_property
    def _slopes(self):
        d = self.basis.d_even
        return act(d, self.x_a, np.matmul), act(d, self.x_b, np.matmul)

    @cached_property
    def length(self) -> np.ndarray:
        return self.x_b - self.x_a

    @cached_property
    def x(self) -> np.ndarray:
        """x at the nodes, shape (n, n_theta)."""
        return self.x_a[None, :] + self.length[None, :] * (1 + self.s[:, None]) / 2

    @cached_property
    def alpha(self) -> np.ndarray:
        return 2.0 / self.length

    @cached_property
    def beta(self) -> np.ndarray:
        xa1, xb1 = self._slopes
        return (2 * xa1[None, :] + (xb1 - xa1)[None, :] * (1 + self.s[:, None])) \
            / self.length[None, :]

    def _b(self, a, u):
        """Broadcast a (n, n_theta) or (n_theta,) coefficient against u."""
        if not isinstance(a, Dual):
            a = np.asarray(a)
        if a.ndim == 1:
            a = a[None, :]
        return a.reshape(a.shape + (1,) * (u.ndim - 2))

    def ds(self, u):
        return along_s(self._ds, u)

    def dx(self, u):
        """d/dx at fixed theta."""
        return self._b(self.alpha, u) * self.ds(u)

    def dtheta(self, u, parity: str = "even"):
        """d/dtheta at fixed x of an even ('even') or odd ('odd') function."""
        D = self.basis.d_even if parity == "even" else self.basis.d_odd
        return along_theta(D, u) - self._b(self.beta, u) * self.ds(u)

    def derivatives(self, u) -> dict:
        """The polar derivatives of an even field up to second order (each
        s-derivative taken once: u_s serves u_x and u_theta, (u_theta)_s
        serves u_xtheta and u_thetatheta; the same numbers as :meth:`dx` and
        :meth:`dtheta`)."""
        alpha, beta = self._b(self.alpha, u), self._b(self.beta, u)
        us = self.ds(u)
        ux = alpha * us
        ut = along_theta(self.basis.d_even, u) - beta * us
        uts = self.ds(ut)
        return {"u": u, "x": ux, "t": ut, "xx": self.dx(ux), "xt": alpha * uts,
                "tt": along_theta(self.basis.d_odd, ut) - beta * uts}

    def laplacian(self, u, d: dict | None = None):
        """grad^2 u = u_xx + u_x / x + u_tt / x^2 (``d``: u's derivatives, if at hand)."""
        d = self.derivatives(u) if d is None else d
        x = self._b(self.x, u)
        return d["xx"] + d["x"] / x + d["tt"] / x ** 2

    def biharmonic(self, u, d: dict | None = None):
        """grad^4 u (``d``: u's derivatives, if at hand)."""
        return self.laplacian(self.laplacian(u, d))

    def bracket(self, da: dict, db: dict, u_like):
        """[a, b] of Eq. 4-5 (polar form) from two derivative dicts."""
        x = self._b(self.x, u_like)
        a_t = da["xt"] / x - da["t"] / x ** 2
        b_t = db["xt"] / x - db["t"] / x ** 2
        return (da["xx"] * (db["x"] / x + db["tt"] / x ** 2)
                + db["xx"] * (da["x"] / x + da["tt"] / x ** 2) - 2 * a_t * b_t)

    def identity(self) -> np.ndarray:
        """The identity as a batch: shape (n, n_theta, n n_theta)."""
        size = self.n * self.basis.n
        return np.eye(size).reshape(self.n, self.basis.n, size)
