"""Following the sheet from the axisymmetric state into the wrinkled one.

:func:`follow` (docs/postbuckling.md section 4):

1. the axisymmetric branch (one angular point, exact for any number) from
   the plate, with the sign of det J_1 (the Jacobian restricted to harmonic
   m) watched at every lift: a change brackets the bifurcation, which
   :func:`postbuckling.bifurcation.locate` converges;
2. branch switching: the first two wrinkled states at amplitudes
   eps = seed, 2 seed along the null vector v of J_1, with the lift free
   (the row v . q = eps); delta - d_w = kappa eps^2 says super- (kappa > 0)
   or subcritical;
3. pseudo-arclength in the (delta, eps) plane: predictor by the secant,
   corrector Newton on G = 0 and t_delta (delta - delta_p) + t_eps (eps -
   eps_p) = 0, step halved on failure and grown by 3/2 after an easy step;
   folds in delta are passed because eps keeps growing;
4. at every requested lift the path crosses, a Newton solve at that lift
   from the interpolated path gives the reported Step.
"""
from __future__ import annotations

import math

import numpy as np

from basestates.blas import single_threaded

from basestates import Problem

from .axisymmetric import DELTA_PLATE, GROWTH, axisymmetric_branch, spread
from .bifurcation import harmonic_columns, locate, restricted_jacobian
from .branch import Branch, PathPoint, Step
from .contact import violations
from .fvk import Discretisation
from .newton import NewtonError, solve, solve_bordered
from .observables import amplitude, contact_extremes, energy, force
from .settings import DEFAULTS, Settings

__all__ = ["follow", "check_problem", "discretisation"]

#: easy corrector: grow the step after this many Newton iterations or fewer
EASY = 4
#: the window above d_w (relative) in which a = C (d - d_w)^(1/2) is fitted
FIT_WINDOW = 0.1            # Branch.amplitude_coefficient


def check_problem(problem: Problem, m) -> None:
    """Refuse, by name, what stage 1 does not solve."""
    if not isinstance(problem, Problem):
        raise TypeError("problem must be a basestates.Problem")
    if problem.tau != 0:
        raise ValueError(f"tau = {problem.tau:g}: the 2-D solver is frictionless (stage 1); "
                         "give --tau 0 (or --mu 0)")
    if math.isinf(problem.A):
        raise ValueError("a/l_g = inf: the 2-D solver needs a finite sheet (its flat patch "
                         "ends at the edge); give --a-over-lg, e.g. 33.5")
    if problem.outer != "sliding":
        raise ValueError(f"outer = {problem.outer!r}: the 2-D solver couples to the flat "
                         "sheet (outer = 'sliding')")
    if problem.gravity != 1:
        raise ValueError(f"gravity = {problem.gravity:g}: the 2-D solver is the heavy "
                         "sheet (gravity = 1)")
    if isinstance(m, bool) or int(m) != m or m < 2:
        raise ValueError(f"m = {m!r}: the number of folds must be an integer >= 2")


def discretisation(problem, m, settings: Settings, n_theta=None) -> Discretisation:
    return Discretisation(problem, int(m), settings.n_in, settings.n_out,
                          settings.n_theta if n_theta is None else n_theta)


def _check_range(d_range) -> tuple:
    d = np.atleast_1d(np.asarray(d_range, dtype=float))
    if d.size < 1 or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError(f"d_range = {list(d_range)!r}: lifts d/h must be finite and > 0")
    if np.any(np.diff(d) <= 0):
        raise ValueError("d_range: the lifts d/h must increase")
    return tuple(float(x) for x in d)


def _step(disc, q, delta, its, wrinkled, settings, F_axi) -> Step:
    a, p2p = amplitude(disc, q, settings.circle)
    if not wrinkled:
        a, p2p = 0.0, 0.0
    v = violations(disc, q, delta)
    R = disc.unpack(q).R
    return Step(float(delta), force(disc, q), float(F_axi), a, p2p, R.copy(),
                disc.basis.points.copy(), *contact_extremes(disc, q), energy(disc, q, delta),
                int(its), True, bool(wrinkled), v.ok, q)


def _scan_axisymmetric(problem, m, d_range, settings, tick):
    """Axisymmetric states at the requested lifts and at a geometric grid,
    and the first bracket where det J_1 changes sign (or None)."""
    one = discretisation(problem, m, settings, 1)
    two = discretisation(problem, m, settings, 2)
    lifts = sorted(set(d_range) | set(_geometric(DELTA_PLATE * 20, d_range[-1])))
    states = axisymmetric_branch(one, lifts)
    signs = []
    for s in states:
        J1 = restricted_jacobian(two, spread(two, s.q), s.delta)
        signs.append(np.linalg.slogdet(J1)[0])
    bracket = None
    for i in range(1, len(states)):
        if signs[i] != signs[i - 1]:
            bracket = (i - 1, i)
            break
    return one, states, bracket


def _geometric(lo, hi):
    out = [lo]
    while out[-1] * GROWTH < hi:
        out.append(out[-1] * GROWTH)
    return out


def _fit_coefficient(disc, path, d_w, settings):
    """C of a = C (d - d_w)^(1/2), least squares over the arclength points
    within FIT_WINDOW above d_w (None when fewer than two)."""
    pts = [(p.delta - d_w, amplitude(disc, p.q, settings.circle)[0]) for p in path
           if 0 < p.delta - d_w <= FIT_WINDOW * d_w]
    if len(pts) < 2:
        return None
    x, a = np.array(pts).T
    return float(np.sqrt(np.sum(a ** 2 * x) / np.sum(x ** 2)))


@single_threaded
def follow(problem: Problem, m: int, d_range, settings: Settings | None = None, *,
           progress=None, on_step=None, resume: Branch | None = None) -> Branch:
    """Follow the lifted sheet through the m-fold wrinkling bifurcation.

    Parameters
    ----------
    problem : Problem       frictionless (tau = 0), finite sheet
    m : int                 the number of folds (m-fold symmetric states)
    d_range : increasing lifts d / h at which states are reported
    settings : Settings     resolution and continuation (default DEFAULTS)
    progress : callable(n)  called with the number of requested lifts done
    on_step : callable(Branch)  called with the branch so far after every step
    resume : Branch         a partial branch of the same problem, m, settings and
                            d_range; its steps are kept and its path continued

    Returns
    -------
    Branch (never raises for a path that stops early: ``complete`` is then
    False and ``message`` says why).
    """
    settings = DEFAULTS if settings is None else settings
    check_problem(problem, m)
    d_range = _check_range(d_range)
    if resume is not None:
        same = (resume.problem == problem and resume.m == m
                and resume.settings == settings and tuple(resume.d_range) == d_range)
        if not same:
            raise ValueError("resume: the stored branch has another problem, m, settings "
                             "or d-range; use the same options (or a new file)")
    disc = discretisation(problem, m, settings)
    tick = progress or (lambda n: None)

    one, states, bracket = _scan_axisymmetric(problem, m, d_range, settings, tick)
    by_delta = {s.delta: s for s in states}
    F_axi = {d: force(one, by_delta[d].q) for d in d_range}
    if bracket is None:
        steps = [_step(disc, spread(disc, by_delta[d].q), d, by_delta[d].iterations, False,
                       settings, F_axi[d]) for d in d_range]
        tick(len(steps))
        return Branch(problem, m, settings, d_range, None, None, None, None, tuple(steps))

    lo, hi = states[bracket[0]], states[bracket[1]]
    bif = locate(disc, (lo.delta, hi.delta), axi_start=lo)
    d_w = bif.delta
    steps = list(resume.steps) if resume is not None else []
    done = {s.d_over_h for s in steps}

    def emit(step):
        steps.append(step)
        done.add(step.d_over_h)
        tick(len(done))
        if on_step is not None:
            on_step(_branch(complete=False))

    def _branch(complete, message=""):
        return Branch(problem, m, settings, d_range, d_w, supercritical, curvature,
                      _fit_coefficient(disc, path, d_w, settings), tuple(steps), tuple(path), complete,
                      message)

    supercritical = curvature = None
    path = list(resume.path) if resume is not None else []
    for d in d_range:
        if d < d_w and d not in done:
            s = by_delta[d]
            emit(_step(disc, spread(disc, s.q), d, s.iterations, False, settings, F_axi[d]))

    V = harmonic_columns(disc) @ bif.mode
    n_w = disc.sizes[0]
    row = np.zeros(disc.size)             # eps: W's projection on the mode (in h)
    row[:n_w] = V[:n_w] / (V[:n_w] @ V[:n_w])
    q_b = bif.q
    targets = [d for d in d_range if d >= d_w and d not in done]

    def land(a, b) -> str:
        """Report every requested lift between path points a and b ('' or why not)."""
        crossed = [d for d in targets if (a.delta < d <= b.delta) or (b.delta <= d < a.delta)]
        for d in sorted(crossed, reverse=b.delta < a.delta):
            w = (d - a.delta) / (b.delta - a.delta)
            try:
                landed = solve(disc, a.q + w * (b.q - a.q), d, settings.tol, settings.max_iter)
            except NewtonError as exc:
                return f"no converged state at d/h = {d:g}: {exc}"
            emit(_step(disc, landed.q, d, landed.iterations, True, settings, F_axi[d]))
            targets.remove(d)
        return ""

    if len(path) < 2:
        path = []
        previous = PathPoint(d_w, 0.0, q_b)
        guess = q_b + settings.seed * V
        for eps in (settings.seed, 2 * settings.seed):
            try:
                sol = solve_bordered(disc, guess, d_w, row, 0.0, eps, settings.tol,
                                     settings.max_iter)
            except NewtonError as exc:
                return _branch(False, f"branch switching failed at eps = {eps:g} h: {exc}")
            path.append(PathPoint(sol.delta, eps, sol.q))
            why = land(previous, path[-1])
            if why:
                return _branch(False, why)
            previous = path[-1]
            guess = q_b + 2 * (sol.q - q_b)
    p1, p2 = path[0], path[1]
    curvature = float((p2.delta - p1.delta) / (p2.epsilon ** 2 - p1.epsilon ** 2))
    supercritical = curvature > 0

    spacing = float(np.min(np.diff(d_range))) if len(d_range) > 1 else settings.step
    ds = min(settings.step, spacing,
             2 * float(np.hypot(path[-1].delta - path[-2].delta,
                                path[-1].epsilon - path[-2].epsilon)))
    n_steps = 0
    message = ""
    while targets and n_steps < settings.max_steps:
        a, b = path[-2], path[-1]
        chord = np.array([b.delta - a.delta, b.epsilon - a.epsilon])
        length = float(np.hypot(*chord))
        t = chord / length
        pred_d, pred_e = b.delta + ds * t[0], b.epsilon + ds * t[1]
        guess = b.q + (ds / length) * (b.q - a.q)
        try:
            sol = solve_bordered(disc, guess, pred_d, t[1] * row, t[0],
                                 t[0] * pred_d + t[1] * pred_e, settings.tol,
                                 settings.max_iter)
        except NewtonError:
            ds /= 2
            if ds < settings.min_step:
                message = (f"the arclength step fell below min_step = {settings.min_step:g} "
                           f"near d/h = {b.delta:.4g}")
                break
            continue
        n_steps += 1
        new = PathPoint(sol.delta, float(row @ sol.q), sol.q)
        v = violations(disc, sol.q, sol.delta)
        if not v.ok:
            message = f"contact conditions fail near d/h = {sol.delta:.4g}: {v.describe()}"
            break
        path.append(new)
        message = land(b, new)
        if message:
            break
        if sol.iterations <= EASY:
            ds = min(1.5 * ds, settings.step, spacing)
    else:
        if targets:
            message = f"max_steps = {settings.max_steps} arclength steps were not enough"
    return _branch(not targets and not message, message)
