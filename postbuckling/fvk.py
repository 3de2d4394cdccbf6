"""The discrete Foppl-von Karman equations of the lifted sheet (stage 1).

Unknowns (docs/postbuckling.md section 2): the deflection W and the Airy
function Phi on the lifted patch x0 < x < R(theta), Phi on the flat patch
R(theta) < x < A (where W = 0), and the detachment line R(theta) itself,
all at the angular collocation points.  The equations, in the toolkit's
units (docs/derivation.md section 1):

    lifted:  grad^4 W - [Phi, W] + 1 = 0,   grad^4 Phi + 6 (1 - nu^2) [W, W] = 0
    flat:    grad^4 Phi = (1 - nu) f / x   (W = 0, p = 1 > 0; f = tau / A the
                                           sliding friction, 0 frictionless)

with [a, b] the bracket of Eqs. 4-5 (sigma_rr = Phi_r / r + Phi_tt / r^2,
sigma_tt = Phi_rr), collocated on the n - 4 first-kind points of each patch
(rectangular collocation), and the boundary rows

    x = x0:       W = delta, W_x = 0;  (Phi, x0 Phi_x, x0^2 Phi_xx, x0^3 Phi_xxx)
                  in the span of the regular punch solutions x^n, x^(n+2) of
                  each harmonic n (the Dirichlet-to-Neumann condition)
    x = R(theta): W = W_x = W_xx = 0 (contact, slope and moment continuous);
                  Phi, Phi_x, Phi_xx, Phi_xxx continuous (same material), up
                  to the jumps J0..J3 of the friction's potential
                  (:mod:`postbuckling.friction`; 0 frictionless); where the
                  angular basis holds harmonic 1 (Bloch block j = 1), the
                  lifted Phi carries the Kelvin field of the friction's net
                  force, held by the indenter as a point force at the centre
    x = A:        Phi = 0, Phi_x = f A^2 (sigma_rr = sigma_rtheta = 0, gauge).

The unilateral contact is carried by the topology (lifted inside R(theta),
resting outside); :mod:`postbuckling.contact` checks the complementarity
conditions on every converged state.  The Jacobian is analytic in the fields
(the same operator functions applied to the identity) and exact in R(theta)
by complex step.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from basestates import Problem, chebyshev

from . import friction
from .angular import Sector
from .dual import ZERO, act, materialise, stack
from .mapped import Patch, along_s, along_theta

__all__ = ["Discretisation", "Fields", "EXTENDED", "residual", "jacobian", "harmonic_rows", "punch_jets",
           "punch_rows", "row_blocks", "projection"]

_STEP = 1e-30          # complex step in R
#: the precision of :func:`residual` at a real state.  The collocated rows of
#: fourth derivatives make the equilibrated Jacobian's condition number grow
#: like N^7 (7e12 at (80, 30, 16)), and the rounding of the residual's own
#: evaluation, through it, sets the update at which Newton stops shrinking:
#: about 3e-10 of the unknowns at (64, 24, 12), 4e-7 at (128, 57, 42).  Long
#: double (a 64-bit mantissa on x86-64, eps 1.1e-19) lowers that floor by the
#: ratio of the epsilons; where long double is double, it is float64's floor.
EXTENDED = np.longdouble
#: the entries (points x columns) of one batch of the Jacobian's field columns
_CHUNK = 1_500_000


@dataclass(frozen=True)
class Fields:
    """One state's unknowns as arrays: W, Phi on the lifted patch, Phi on the
    flat patch (each (n_s, n_theta)) and R at the angular points."""

    W: np.ndarray
    phi_in: np.ndarray
    phi_out: np.ndarray
    R: np.ndarray

    def resampled(self, A, S_in=None, S_out=None) -> "Fields":
        """The fields at other points: A (other angular points x these) on
        every field and on R, S_in and S_out (other radial points x these)
        on the lifted and the flat patch (None: the same radial points)."""
        def radial(S, v):
            return v if S is None else S @ v
        return Fields(radial(S_in, self.W) @ A.T, radial(S_in, self.phi_in) @ A.T,
                      radial(S_out, self.phi_out) @ A.T, A @ self.R)


@dataclass(frozen=True)
class Discretisation:
    """The discrete problem: a Problem, the symmetry m and the resolution.

    Parameters
    ----------
    problem : Problem     finite sheet (A < inf); with tau > 0 the contact
                          region slides everywhere (complete slip)
    m : int               m-fold symmetry (the sector 0 < theta < pi / m)
    n_in, n_out : int     Chebyshev points on the lifted and the flat patch
    n_theta : int         angular points (harmonics 0, m, ..., (n_theta - 1) m);
                          1 is the axisymmetric problem
    dealias : bool        the angular Galerkin form with the 3/2 rule
                          (:func:`residual`): the equations are evaluated on
                          ceil(3 n_theta / 2) angular points and projected on
                          the n_theta harmonics; False: collocation at the
                          n_theta points
    """

    problem: Problem
    m: int
    n_in: int
    n_out: int
    n_theta: int
    dealias: bool = False

    def with_theta(self, n_theta: int) -> "Discretisation":
        """The same problem and radial resolution with n_theta angular points."""
        return Discretisation(self.problem, self.m, self.n_in, self.n_out, n_theta,
                              self.dealias)

    @cached_property
    def quadrature(self) -> tuple:
        """(fine, I, P) of the dealiased form: the collocation Discretisation on
        ceil(3 n_theta / 2) points, the interpolation I (fine points <- the
        n_theta values of an even function) and the projection P (n_theta
        values of the truncated cosine series <- fine values)."""
        fine = Discretisation(self.problem, self.m, self.n_in, self.n_out,
                              -(-3 * self.n_theta // 2))
        I = self.basis.evaluate(self.basis.to_coefficients, fine.basis.points)
        P = self.basis.evaluate(fine.basis.to_coefficients[:self.n_theta], self.basis.points)
        return fine, I, P

    @cached_property
    def basis(self) -> Sector:
        return Sector(self.m, self.n_theta)

    @cached_property
    def sizes(self) -> tuple:
        t = self.n_theta
        return (self.n_in * t, self.n_in * t, self.n_out * t, t)

    @property
    def size(self) -> int:
        return sum(self.sizes)

    def unpack(self, q) -> Fields:
        a, b, c, _ = np.cumsum(self.sizes)
        t = self.n_theta
        return Fields(q[:a].reshape(self.n_in, t), q[a:b].reshape(self.n_in, t),
                      q[b:c].reshape(self.n_out, t), q[c:])

    def pack(self, fields: Fields) -> np.ndarray:
        return np.concatenate([np.ravel(fields.W), np.ravel(fields.phi_in),
                               np.ravel(fields.phi_out), np.ravel(fields.R)])

    def patches(self, R) -> tuple:
        x0 = np.full(self.n_theta, self.problem.x0)
        A = np.full(self.n_theta, self.problem.A)
        return (Patch(self.n_in, self.basis, x0 + 0 * R, R),
                Patch(self.n_out, self.basis, R, A + 0 * R))

    @cached_property
    def punch_rows(self) -> np.ndarray:
        """(n_theta, 2, 4): the rows whose null space is spanned by the scaled
        jets of the regular punch solutions (:func:`punch_jets`)."""
        return punch_rows(self.basis.wavenumbers)

    @cached_property
    def delta_rows(self) -> np.ndarray:
        """Indices of the rows W(x0) - delta (the only delta-dependence)."""
        t = self.n_theta
        start = (self.n_in - 4) * t
        return np.arange(start, start + t)

    @cached_property
    def row_spaces(self) -> list:
        """(number of rows over theta, 'value' | 'coefficient') of each row block."""
        ni, no = self.n_in, self.n_out
        return [(ni - 4, "value"), (5, "value"), (ni - 4, "value"), (2, "coefficient"),
                (no - 4, "value"), (4, "value"), (2, "value")]


def punch_rows(wavenumbers) -> np.ndarray:
    """(len, 2, 4): for each wavenumber n, two rows whose null space is
    spanned by the two columns of :func:`punch_jets` (n)."""
    return np.array([np.linalg.svd(punch_jets(n))[0][:, 2:].T for n in wavenumbers])


def punch_jets(n) -> np.ndarray:
    """(4, 2): the scaled jets (1, p, p(p-1), p(p-1)(p-2)) of (x/x0)^p,
    p = n, n + 2: the regular Michell solutions of harmonic n in the punch."""
    p = np.array([n, n + 2.0])
    return np.stack([np.ones(2), p, p * (p - 1), p * (p - 1) * (p - 2)])


def projection(n):
    """The Driscoll-Hale resampling of n second-kind values onto the n - 4
    first-kind points where the fourth-order equations are collocated."""
    return chebyshev.resample(n, n - 4)


def _batch(a, like):
    """a (n_s, n_theta) broadcast against a field ``like`` with batch axes."""
    return a.reshape(a.shape + (1,) * (like.ndim - a.ndim))


def _per_theta(a, like):
    """a (n_theta,) broadcast against ``like[i]`` (a row of a field)."""
    return a.reshape((-1,) + (1,) * (like.ndim - 2))


def row_blocks(disc, f: Fields, delta, d: Fields | None = None) -> list:
    """The row blocks: the residual at f (d None), or its linearisation at f
    in the field directions d (batched, R held fixed; a field of d may be
    :data:`~postbuckling.dual.ZERO`, whose terms then cost nothing).  With
    f's arrays :class:`~postbuckling.dual.Dual`, the residual and its changes
    (postbuckling.bloch)."""
    pr = disc.problem
    inner, outer = disc.patches(f.R)
    ww = pr.kappa / 2          # 6 (1 - nu^2): the coefficient of [W, W] in compatibility
    lin = d is not None
    W, Pi, Po = (d.W, d.phi_in, d.phi_out) if lin else (f.W, f.phi_in, f.phi_out)
    like = next(a for a in (W, Pi, Po) if a is not ZERO)      # the batch's shape
    sc_in = _per_theta((inner.length / 2) ** 4, like)
    sc_out = _per_theta((outer.length / 2) ** 4, like)
    P_in, P_out = projection(disc.n_in), projection(disc.n_out)

    dW0 = inner.derivatives(f.W)
    dP0 = inner.derivatives(f.phi_in)
    if lin:
        dW0 = {k: _batch(v, like) for k, v in dW0.items()}
        dP0 = {k: _batch(v, like) for k, v in dP0.items()}
        dW, dP = inner.derivatives(W), inner.derivatives(Pi)
        eq_w = inner.biharmonic(W, dW) - inner.bracket(dP0, dW, like) \
            - inner.bracket(dP, dW0, like)
        eq_p = inner.biharmonic(Pi, dP) + 2 * ww * inner.bracket(dW0, dW, like)
    else:
        eq_w = inner.biharmonic(W, dW0) - inner.bracket(dP0, dW0, W) + pr.gravity
        eq_p = inner.biharmonic(Pi, dP0) + ww * inner.bracket(dW0, dW0, W)
    fr = 0.0 if lin else pr.friction          # the friction's terms are constant in the fields
    # harmonic 1 with friction (a Bloch block j = 1): the point force's Kelvin
    # field; its part x theta k' adds sigma_rr = -2 k / x to the bracket
    # (friction module docstring), its part b x log(x) k is in Pi
    k = friction.point_force(disc.basis, f.R, fr) if fr and friction.resonant(
        disc.basis.wavenumbers) else None
    if k is not None:
        eq_w = eq_w + 2 * k / inner.x * dW0["xx"]
    eq_w = sc_in * along_s(P_in, eq_w)
    eq_p = sc_in * along_s(P_in, eq_p)

    h_in = _per_theta(inner.length / 2, like)
    dW_own, dP_own = (dW, dP) if lin else (dW0, dP0)        # the derivatives of W, Pi
    Wx, Wxx = dW_own["x"], dW_own["xx"]
    w_bc = stack([W[0] - (0 if lin else delta), h_in * Wx[0], W[-1], h_in * Wx[-1],
                     h_in ** 2 * Wxx[-1]])

    jets_in = [Pi, dP_own["x"], dP_own["xx"]]
    jets_in.append(inner.dx(jets_in[-1]))
    x0 = pr.x0
    regular = [x0 ** j * jets_in[j][0] for j in range(4)]
    if k is not None:                         # the indenter's rows see Pi less Kelvin's log part
        regular = [a - b for a, b in zip(regular, friction.kelvin_log_jets(k, x0, pr.nu))]
    punch = stack(regular)                                              # (4, t, ...)
    coeff = act(disc.basis.to_coefficients, punch,
                lambda C, u: np.tensordot(C, u, axes=(1, 1)))           # (t, 4, ...)
    punch_eqs = act(disc.punch_rows, coeff, lambda P, c: np.einsum("kij,kj...->ik...", P, c))

    eq_o = outer.biharmonic(Po)
    if fr:
        eq_o = eq_o - friction.flat_source(outer.x, fr, pr.nu)
    eq_o = sc_out * along_s(P_out, eq_o)
    jets_out = [Po]
    for _ in range(3):
        jets_out.append(outer.dx(jets_out[-1]))
    jumps = friction.jumps(disc.basis, f.R, fr, pr.nu) if fr else [0.0] * 4
    iface = stack([h_in ** j * (jets_in[j][-1] - jets_out[j][0] - jumps[j]) for j in range(4)])
    h_out = _per_theta(outer.length / 2, like)
    edge = stack([Po[-1], h_out * (jets_out[1][-1] - friction.edge_slope(pr.A, fr))])
    return [eq_w, w_bc, eq_p, punch_eqs, eq_o, iface, edge]


def _flat(blocks, batch: int | None = None, disc=None):
    """The rows in order; ``batch``: the number of columns (then ZERO blocks
    are zeros of their row count, from ``disc``)."""
    if batch:
        t = disc.n_theta
        return np.concatenate([materialise(b, (count, t, batch)).reshape(-1, batch)
                               for b, (count, _) in zip(blocks, disc.row_spaces)])
    return np.concatenate([np.ravel(b) for b in blocks])


def _projected(disc, blocks, P) -> list:
    """The fine grid's row blocks projected on disc's harmonics: value rows
    through P, coefficient rows truncated."""
    return [b if b is ZERO else along_theta(P, b) if space == "value" else b[:, :disc.n_theta]
            for b, (_, space) in zip(blocks, disc.row_spaces)]


def _on_fine(f: Fields, I) -> Fields:
    """f's cosine series at the fine grid's points (ZERO and None kept)."""
    def fine(v):
        return v if v is None or v is ZERO else I @ v if v.ndim == 1 else along_theta(I, v)
    return Fields(fine(f.W), fine(f.phi_in), fine(f.phi_out), fine(f.R))


def residual(disc: Discretisation, q, delta: float) -> np.ndarray:
    """The residual G(q; delta) of the discrete equations (module docstring).

    With ``disc.dealias`` the angular Galerkin form: the fields' cosine
    series (and R's) evaluated on the finer grid of ``disc.quadrature``, the
    equations there, and their cosine coefficients 0 .. n_theta - 1 by that
    grid's transform (the 3/2 rule: exact for the quadratic bracket of two
    resolved fields), as values at the n_theta points.

    A real q is evaluated in :data:`EXTENDED` precision and the residual
    returned in float64: the rounding of the evaluation, amplified by the
    Jacobian's condition number, is Newton's floor (docs/postbuckling.md
    section 5, "Newton's floor").  A complex q (the complex step of
    :func:`jacobian`) is evaluated in complex128."""
    q = np.asarray(q)
    real = not np.iscomplexobj(q)
    f = disc.unpack(q.astype(EXTENDED) if real else q)
    if disc.dealias and disc.n_theta > 1:
        fine, I, P = disc.quadrature
        G = _flat(_projected(disc, row_blocks(fine, _on_fine(f, I), delta), P))
    else:
        G = _flat(row_blocks(disc, f, delta))
    return G.astype(float) if real else G


def jacobian(disc: Discretisation, q, delta: float) -> np.ndarray:
    """dG/dq: analytic in the fields, complex step in R(theta) (the same
    form as :func:`residual`, collocated or dealiased)."""
    f = disc.unpack(q)
    inner, outer = disc.patches(f.R)
    n_w, n_p, n_o, n_r = disc.sizes
    cols = []
    dealias = disc.dealias and disc.n_theta > 1
    if dealias:
        fine, I, P = disc.quadrature
        state = _on_fine(f, I)
    t_eval = fine.n_theta if dealias else disc.n_theta
    for k, patch in enumerate((inner, inner, outer)):       # one field block at a time
        eye = patch.identity()
        size = eye.shape[-1]
        width = max(1, _CHUNK // (patch.n * t_eval))        # columns per pass: bounded memory
        for c0 in range(0, size, width):
            parts = [ZERO] * 3
            parts[k] = eye[..., c0:c0 + width]
            d = Fields(parts[0], parts[1], parts[2], None)
            if dealias:
                blocks = _projected(disc, row_blocks(fine, state, delta, _on_fine(d, I)),
                                    P)
            else:
                blocks = row_blocks(disc, f, delta, d)
            cols.append(_flat(blocks, parts[k].shape[-1], disc))
    J = np.hstack(cols + [np.zeros((disc.size, n_r))])
    start = n_w + n_p + n_o
    for j in range(n_r):
        qc = np.asarray(q, dtype=complex).copy()
        qc[start + j] += 1j * _STEP
        J[:, start + j] = residual(disc, qc, delta).imag / _STEP
    return J


def harmonic_rows(disc: Discretisation, matrix, k: int = 1) -> np.ndarray:
    """The rows of ``matrix`` (rows ordered as the residual) projected on the
    k-th angular harmonic: cosine coefficient k of every value row block,
    coefficient k of the coefficient blocks."""
    t = disc.n_theta
    out, start = [], 0
    to_coef = disc.basis.to_coefficients[k]
    for count, space in disc.row_spaces:
        block = matrix[start:start + count * t].reshape((count, t) + matrix.shape[1:])
        out.append(np.tensordot(to_coef, block, axes=(0, 1)) if space == "value"
                   else block[:, k])
        start += count * t
    return np.concatenate(out)
