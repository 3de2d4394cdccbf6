"""Forward-mode linearisation: a value and its first-order changes.

A :class:`Dual` holds a value ``b`` (an array) and its changes ``t`` along a
batch of directions (the same shape plus one trailing batch axis), so that
evaluating the residual of :mod:`postbuckling.fvk` on Duals gives the
residual and its Jacobian times the directions at once (the product rule
done by the arithmetic, (b1 + e t1)(b2 + e t2) = b1 b2 + e (b1 t2 + t1 b2)).
Used for the linearisation about a wrinkled state in Bloch waves
(:mod:`postbuckling.bloch`), where the changes have a different angular
structure from the value: a linear map that acts differently on the two
parts is a :class:`Pair` (``base`` on the value, ``tangent`` on the changes),
applied by :func:`act`.

Plain arrays broadcast against the value; against the changes they get the
trailing batch axis.

:data:`ZERO` is a direction known to be zero (a field block the Jacobian's
columns do not move): every linear operation of it is ZERO at no cost, and
:func:`stack` and :func:`materialise` give it its shape only at the end.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Dual", "Pair", "act", "stack", "ZERO", "materialise"]


@dataclass(frozen=True)
class Pair:
    """A linear map given separately for the value and for the changes."""

    base: object
    tangent: object


class _Zero:
    """The zero direction: sums drop it, products and linear maps of it are
    itself.  Dividing by it, or any non-linear use, is an error."""

    __array_ufunc__ = None          # ndarray (op) ZERO defers to the operators below
    ndim = 2                        # broadcasts like a field without batch axes

    def __add__(self, other):
        return self if _is_zero(other) else other

    __radd__ = __add__

    def __sub__(self, other):
        return self if _is_zero(other) else -other

    def __rsub__(self, other):
        return other

    def __neg__(self):
        return self

    def __mul__(self, other):
        return self

    __rmul__ = __mul__

    def __truediv__(self, other):
        return self

    def __getitem__(self, key):
        return self

    def __repr__(self):
        return "ZERO"


ZERO = _Zero()


def _is_zero(x) -> bool:
    return x is ZERO or (np.isscalar(x) and x == 0)


def materialise(x, shape) -> np.ndarray:
    """x itself, or zeros of ``shape`` if x is :data:`ZERO`."""
    return np.zeros(shape) if x is ZERO else x


def _split(x):
    if isinstance(x, Dual):
        return x.b, x.t
    return x, None


def _lift(a):
    """A plain operand against the changes: one more (batch) axis."""
    a = np.asarray(a)
    return a[..., None]


@dataclass(frozen=True, eq=False)
class Dual:
    """A value ``b`` with the changes ``t`` (shape ``b.shape + (batch,)``)."""

    b: np.ndarray
    t: np.ndarray

    __array_ufunc__ = None          # ndarray (op) Dual defers to Dual's reflected operators

    @property
    def ndim(self) -> int:
        return np.ndim(self.b)

    @property
    def shape(self) -> tuple:
        return np.shape(self.b)

    def __getitem__(self, index):
        """Indexes the value's axes (the changes keep their batch axis last)."""
        return Dual(self.b[index], self.t[index])

    def reshape(self, shape):
        """The value reshaped to ``shape`` (an int or a tuple), the changes alike."""
        b = np.reshape(self.b, shape)
        return Dual(b, np.reshape(self.t, b.shape + self.t.shape[-1:]))

    def __neg__(self):
        return Dual(-self.b, -self.t)

    def __add__(self, other):
        ob, ot = _split(other)
        return Dual(self.b + ob, self.t + (ot if ot is not None else 0.0))

    __radd__ = __add__

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __mul__(self, other):
        ob, ot = _split(other)
        if ot is None:
            return Dual(self.b * ob, self.t * _lift(ob))
        return Dual(self.b * ob, self.t * _lift(ob) + _lift(self.b) * ot)

    __rmul__ = __mul__

    def __truediv__(self, other):
        ob, ot = _split(other)
        if ot is None:
            return Dual(self.b / ob, self.t / _lift(ob))
        q = self.b / ob
        return Dual(q, (self.t - _lift(q) * ot) / _lift(ob))

    def __rtruediv__(self, other):
        q = other / self.b
        return Dual(q, -_lift(q / self.b) * self.t)

    def __pow__(self, p):
        if int(p) != p:
            raise ValueError("Dual ** p: integer powers only")
        p = int(p)
        if p == 0:
            return Dual(np.ones_like(self.b), np.zeros_like(self.t))
        return Dual(self.b ** p, _lift(p * self.b ** (p - 1)) * self.t)


def act(M, u, apply):
    """``apply(M, u)`` for a linear ``apply``; on a Dual, M's ``base`` (or M
    itself) acts on the value and its ``tangent`` on the changes, whose
    trailing batch axis ``apply`` must carry along."""
    if u is ZERO:
        return ZERO
    if not isinstance(u, Dual):
        return apply(M.base if isinstance(M, Pair) else M, u)
    base, tangent = (M.base, M.tangent) if isinstance(M, Pair) else (M, M)
    return Dual(apply(base, u.b), apply(tangent, u.t))


def stack(items):
    """np.stack along a new first axis of arrays and Duals (a plain array: no
    changes; :data:`ZERO` items take the others' shape, all ZERO: ZERO)."""
    arrays = [x for x in items if x is not ZERO]
    if not arrays:
        return ZERO
    if len(arrays) < len(items):
        shape = np.shape(arrays[0].b if isinstance(arrays[0], Dual) else arrays[0])
        items = [np.zeros(shape) if x is ZERO else x for x in items]
    duals = [x for x in items if isinstance(x, Dual)]
    if not duals:
        return np.stack(items)
    batch = duals[0].t.shape[-1]
    ts = [x.t if isinstance(x, Dual) else np.zeros(np.shape(x) + (batch,)) for x in items]
    bs = [x.b if isinstance(x, Dual) else x for x in items]
    return Dual(np.stack(bs), np.stack(ts))
