"""Newton's method: the one corrector of every solve and continuation step.

Solves ``F(x) = 0`` from a guess ``x0`` with the Jacobian ``J(x)``.  One
convergence rule, judged on the update (the residual of collocated fourth
derivatives is rounding-dominated and only reported): with the scaled
update ``s_k = max_i |dx_i| / scale_i`` of a full step,

* ``s_k <= tol``: converged ("update below tol");
* ``s_k < floor`` and ``s_k > s_{k-1} / 3``: converged at the rounding floor
  ("rounding floor": the update no longer shrinks, as it would at least
  threefold in Newton's quadratic regime, because rounding sets it);

otherwise, after ``max_iter`` iterations, :class:`NewtonError`.  Options:
``chord`` reuses the LU factors while a step contracts the residual tenfold
(a chord step, the common case from a continuation predictor),
``settle`` keeps them once a full Newton step is below that scaled size and
while the chord steps shrink the update tenfold (the last iterations of a
quadratically converging solve, where a fresh Jacobian buys nothing); a
chord step that stalls below ``floor`` on factors whose chord step before
shrank the update tenfold is the rounding floor (the factors contract, so
the stall is rounding: the solve ends there, with no fresh Jacobian),
``broyden`` adds Broyden's rank-one update of kept factors from each
step's secant (factors wrong along one direction, e.g. a near-null mode
whose Jacobian carries rounding of its size, then contract), ``damping``
halves a step whose residual does not decrease, ``admissible`` refuses
iterates outside the problem's domain (a trial step is shortened, a
converged one is a failure), ``jvp`` (the Jacobian's product with a
vector) makes every step on kept factors an inexact Newton step: GMRES on
the current Jacobian, preconditioned by those factors
(:func:`pathfollow.linalg.preconditioned_solve`), so that one LU serves a
whole solve, or several, and a fresh Jacobian is taken only where GMRES
fails to converge on the factors at hand.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .linalg import Broyden, Factors, SingularMatrix, preconditioned_solve

__all__ = ["Tolerances", "NewtonResult", "NewtonError", "newton"]


@dataclass(frozen=True)
class Tolerances:
    """When Newton's method has converged (see the module docstring).

    Parameters
    ----------
    tol : float
        The scaled update at which a full step is converged.
    floor : float
        Below it, an update that no longer shrinks threefold is the rounding floor.
    max_iter : int
        Iterations before the solve is given up.
    """

    tol: float = 1e-10
    floor: float = 1e-7
    max_iter: int = 12

    def __post_init__(self):
        if not (0 < self.tol <= self.floor < 1):
            raise ValueError(f"Tolerances: need 0 < tol <= floor < 1 (tol = {self.tol!r}, "
                             f"floor = {self.floor!r})")
        if isinstance(self.max_iter, bool) or int(self.max_iter) != self.max_iter \
                or self.max_iter < 1:
            raise ValueError(f"max_iter = {self.max_iter!r}: must be an integer >= 1")


@dataclass(frozen=True)
class NewtonResult:
    """What a Newton solve met.

    Attributes
    ----------
    x : ndarray           the solution (or, in a NewtonError, the last iterate)
    iterations : int      Newton steps taken
    residual : float      max |F(x)|
    update : float        the last scaled update s_k
    converged : bool      the rule of :class:`Tolerances` was met
    reason : str          'update below tol', 'rounding floor', or why it stopped
    tolerances : Tolerances
    jacobian : ndarray    the last Jacobian evaluated (at the iterate before x,
                          unless ``jacobian_age`` says otherwise)
    factors : Factors     its LU factors (the tangent is one more solve)
    jacobian_age : int    the steps from that Jacobian's iterate to x (1: the
                          iterate before x; more after ``settle``'s chord steps)
    """

    x: np.ndarray
    iterations: int
    residual: float
    update: float
    converged: bool
    reason: str
    tolerances: Tolerances
    jacobian: np.ndarray | None = None
    factors: Factors | None = None
    jacobian_age: int = 1


class NewtonError(RuntimeError):
    """Newton's method did not converge; ``result`` holds the last iterate."""

    def __init__(self, message: str, result: NewtonResult | None = None):
        super().__init__(message)
        self.result = result


def _lu(J, factors):
    """The LU factors of the result's Jacobian J (None without one)."""
    return factors.factors if J is not None and factors is not None else None


def _default_scale(x):
    return max(1.0, float(np.abs(x).max()))


def newton(residual, jacobian, x0, tolerances: Tolerances = Tolerances(), *, scale=None,
           chord: bool = False, settle: float = 0.0, damping: bool = False,
           admissible=None, factors: Factors | None = None, broyden: int = 0,
           equilibrate: bool = True, jvp=None, krylov_rtol: float = 1e-5,
           what: str = "", remedy: str = "") -> NewtonResult:
    """Solve ``residual(x) = 0`` by Newton's method from ``x0``.

    Parameters
    ----------
    residual, jacobian : callable(x) -> ndarray
        F(x) and its Jacobian dF/dx.  ``residual`` may raise ValueError for an
        x outside the problem's domain (a trial step is then shortened).
    x0 : array_like
        The guess.
    tolerances : Tolerances
        The convergence rule's numbers.
    scale : callable(x) -> float or ndarray, optional
        The size of each unknown for the scaled update (default
        ``max(1, max |x|)`` for all).
    chord : bool
        Reuse the LU factors while a step contracts the residual tenfold.
    settle : float
        Reuse the LU factors after a full step whose scaled update is at most
        ``settle``, while each chord step's update is at most a tenth of the
        one before (0: never); a chord step below ``floor`` that stalls
        after one that shrank tenfold is the rounding floor.  The solution
        is the same to within the tolerance; fewer Jacobians are assembled.  Those chord steps do not
        count against ``max_iter`` (a refused one is not a step at all);
        they are bounded by 4 max_iter steps in all.
    damping : bool
        Halve a step (down to 1e-3) whose residual does not decrease.
    admissible : callable(x) -> bool, optional
        False for an x outside the domain: a trial step is shortened (with
        ``damping``) and a converged x outside is a failure.
    factors : Factors, optional
        The LU factors of a Jacobian near x0 (e.g. at the state x0 was
        predicted from): the first step is a chord step on them, kept as
        ``settle`` keeps factors (it needs ``settle`` > 0 to go on with
        them; a chord step that does not shrink tenfold takes a fresh
        Jacobian).  The first step establishes no contraction of its own.
    broyden : int
        While factors are kept (``chord``, ``settle``, ``factors``), each step
        above ``floor`` adds Broyden's rank-one update of them from its
        secant, up to this many (:class:`pathfollow.Broyden`; 0: plain
        chord steps).  Where the factors' error along one direction is of
        the size of the step (a near-null mode of an ill-conditioned
        Jacobian), the chord steps then contract instead of stalling.
    equilibrate : bool
        Row and column equilibration before the LU (:class:`Factors`).
    jvp : callable(x, v) -> ndarray, optional
        J(x) v.  Then a step on factors other than the fresh ones of J(x)
        solves J(x) dx = -F(x) by GMRES preconditioned by them, to
        ``krylov_rtol`` in the scaled unknowns (a Newton step, not a chord
        step), and the factors are kept for the next step; where GMRES does
        not converge (two cycles of 30 iterations), J is assembled and factored afresh
        (that attempt is not a step).  Broyden updates are not made.
    krylov_rtol : float
        GMRES's tolerance (``jvp``).
    what, remedy : str
        The problem and the remedy, for the message of a failure.

    Returns
    -------
    NewtonResult
        ``converged`` True.  Raises :class:`NewtonError` (with the last
        iterate in ``.result``) otherwise.
    """
    tolerances = tolerances if isinstance(tolerances, Tolerances) else Tolerances(**tolerances)
    scale = scale or _default_scale
    x = np.array(x0, dtype=float)
    F = np.asarray(residual(x), dtype=float)
    norm = float(np.abs(F).max())
    previous = np.inf
    J = None
    if factors is not None and not isinstance(factors, Broyden):
        factors = Broyden(factors)
    rfloor = 0.0
    size = np.inf
    age = 0
    contracted = False      # the last settled chord step, on these factors, shrank tenfold
    updated = False         # the factors of the next step have a new Broyden update
    reason = "the iterations ran out"
    it = spent = 0          # steps taken; steps that count against max_iter
    while spent < tolerances.max_iter and it < 4 * tolerances.max_iter:
        it += 1
        spent += 1
        s = scale(x)
        fresh = factors is None
        if fresh:
            age = 0
            J = np.asarray(jacobian(x), dtype=float)
            try:
                factors = Broyden(Factors.of(J, equilibrate))
            except SingularMatrix as exc:
                reason = f"a singular Jacobian ({exc})"
                break
            # the residual level that rounding alone produces
            rfloor = 1e2 * np.finfo(float).eps * float(np.abs(J).sum(axis=1).max()) \
                * float(np.max(s))
        krylov = jvp is not None and not fresh
        if krylov:
            dx = preconditioned_solve(lambda v: jvp(x, v), factors, -F, s, krylov_rtol)
            if dx is None:                  # the factors are too far from J(x): refresh
                factors = None
                it -= 1
                spent -= 1
                continue
        else:
            dx = factors.solve(-F)
        newtonian = fresh or krylov         # a Newton step, not a chord step
        if not np.all(np.isfinite(dx)):
            reason = "a non-finite update"
            break
        step, Ft = 1.0, None
        while True:
            trial = x + step * dx
            nt = np.inf
            if admissible is None or admissible(trial):
                try:
                    Ft = np.asarray(residual(trial), dtype=float)
                    nt = float(np.abs(Ft).max())
                except ValueError:
                    nt = np.inf
            if not damping or not newtonian or nt < max(norm, rfloor) or step < 1e-3:
                break
            step *= 0.5
        if chord and not newtonian and not (nt < max(0.1 * norm, rfloor)):
            factors = None                  # the chord step did not contract: refresh J
            continue
        if not np.isfinite(nt):
            reason = "an iterate outside the domain" if admissible is not None or damping \
                else "a non-finite residual"
            break
        if jvp is None and (not chord or step < 1.0 or nt > 0.1 * norm):
            factors_next = None             # a fresh Jacobian next
        else:
            factors_next = factors          # (jvp: the preconditioner of the next step)
        new_size = float(np.max(np.abs(step * dx) / s))
        settled_step = settle and not newtonian and not chord
        # the first step after a Broyden update corrects the step before it
        # (by up to its size): it must only be shorter; the next one shrinks
        probation = settled_step and updated
        stalled = settled_step and new_size > (1.0 if probation else 0.1) * size
        if stalled and not (contracted and new_size < tolerances.floor):
            factors = None                  # the chord step did not shrink: refresh J;
            it -= 1                         # not a step (a fresh one follows)
            spent -= 1
            continue
        if settled_step:
            spent -= 1                      # a settled chord step is free: it shrinks tenfold
        # these factors contract: the step shrank tenfold (a first step on
        # given factors has nothing to shrink from)
        contracted = settled_step and np.isfinite(size) and new_size <= 0.1 * size
        taken, change = trial - x, Ft - F
        x, F, norm, size = trial, Ft, nt, new_size
        age += 1
        if settle and step == 1.0 and size <= settle:
            factors_next = factors          # settled: a chord step is as good
        updated = False
        if jvp is None and factors_next is not None and len(factors_next.updates) < broyden \
                and size > tolerances.floor:  # (below it the secant is rounding)
            before = factors_next
            factors_next = factors_next.updated(taken, change, taken / s ** 2)
            updated = factors_next is not before
        if step == 1.0 and size <= tolerances.tol:
            reason = "update below tol"
        elif stalled or (step == 1.0 and not probation
                         and tolerances.tol < size < tolerances.floor and size > previous / 3):
            # (stalled: below the floor on factors whose chord step shrank
            # the update tenfold; the stall is rounding, not the factors.  A
            # step after an update corrects the one before: the next decides)
            reason = "rounding floor"
        else:
            previous = size
            factors = factors_next
            continue
        if admissible is not None and not admissible(x):
            reason = "converged outside the domain"
            break
        return NewtonResult(x, it, norm, size, True, reason, tolerances, J, _lu(J, factors), age)
    last = NewtonResult(x, it, norm, size, False, reason, tolerances, J, _lu(J, factors), age)
    raise NewtonError(f"Newton did not converge{' ' + what if what else ''}: {reason} after "
                      f"{it} iterations (last update {size:.2e} of the unknowns' size, "
                      f"residual {norm:.2e})" + (f". {remedy}" if remedy else ""), last)
