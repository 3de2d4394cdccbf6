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

import basestates
from basestates import Problem, chebyshev
from harness.blas import single_threaded
from harness.options import Refused
from pathfollow import (Crossings, Found, Point, Projection, SignChange, Stop, arclength,
                        switch)

from .axisymmetric import GROWTH, axisymmetric_branch, axisymmetric_path, spread
from .bifurcation import harmonic_columns, locate
from .branch import Branch, PathPoint, Step
from .contact import violations
from .fvk import Discretisation, jacobian
from .indicators import Indicators, indicators, length_for, spectra
from .refine import transfer
from .newton import LiftOff, NewtonError, corrector, krylov, solve, unknown_sizes
from .sector import Analyses, HarmonicWatch, SectorWatch, sector_spectrum
from .observables import amplitude, contact_extremes, energy, force
from .settings import DEFAULTS, LIMITS, Settings

__all__ = ["follow", "follow_path", "check_problem", "check_settings", "check_range",
           "check_slip", "discretisation"]

#: easy corrector: grow the step after this many Newton iterations or fewer
EASY = 4
#: the lift d/h where the watch for det J_1's sign starts on the axisymmetric branch
SCAN_START = 1.0


def check_problem(problem: Problem, m) -> None:
    """Refuse, by name, what the 2-D solver does not solve."""
    if not isinstance(problem, Problem):
        raise TypeError("problem must be a basestates.Problem")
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


def check_settings(settings) -> None:
    """Refuse, by name, settings that cannot follow a wrinkled branch."""
    if not isinstance(settings, Settings):
        raise TypeError(f"settings = {settings!r}: give a postbuckling.Settings, e.g. "
                        "Settings(n_in=40)")
    if settings.n_theta < 2:
        raise ValueError(f"n_theta = {settings.n_theta}: a wrinkled state needs n_theta >= 2 "
                         "angular points (harmonics 0 and m); n_theta = 1 is the axisymmetric "
                         "state (python -m postbuckling axisymmetric)")


def check_slip(problem: Problem, d_range) -> float | None:
    """Refuse lifts where the contact region is partly stuck.

    With friction the 2-D solver slides the whole contact region (complete
    slip, docs/postbuckling.md section 9).  On loading from a flat sheet
    (``problem.slip = 'partial'``) that is the state only from the slip onset
    d* on (the stick front r* reaches the edge, :func:`basestates.slip_onset`);
    below it the sheet is partly stuck, which the 2-D solver does not model.
    ``slip = 'complete'`` (the paper's Sec. V) takes the complete-slip
    equations at every lift.  Returns d*/h (None when it does not apply).
    """
    if problem.friction == 0 or problem.slip == "complete":
        return None
    d_star = basestates.slip_onset(problem)
    if min(d_range) < d_star:
        raise ValueError(
            f"d/h = {min(d_range):g} is below the slip onset d*/h = {d_star:.4f} of this "
            "sheet: there the contact region is partly stuck (a stick front inside the "
            "sheet), which the 2-D solver does not model (it slides everywhere); ask for "
            f"lifts d/h >= {d_star:.4f}, or give --slip complete for the paper's "
            "complete slip at every lift")
    return d_star


def _check_onset(d_w: float, d_star: float | None, m: int) -> None:
    """Refuse a branch that wrinkles before the sheet slides everywhere: its
    states past d* carry a partial-slip history the 2-D solver cannot give."""
    if d_star is not None and d_w < d_star:
        raise Refused(
            f"m = {m}: the sheet wrinkles at d_w/h = {d_w:.4f}, before it slides everywhere "
            f"(slip onset d*/h = {d_star:.4f}): at the threshold the contact region is partly "
            "stuck, which the 2-D solver does not model (a large sheet; give --slip complete "
            "for the paper's complete slip at every lift)")


def discretisation(problem, m, settings: Settings, n_theta=None) -> Discretisation:
    """The Discretisation of ``settings`` (n_theta: another angular count)."""
    return Discretisation(problem, int(m), settings.n_in, settings.n_out,
                          settings.n_theta if n_theta is None else n_theta, settings.dealias)


def check_range(d_range) -> tuple:
    """The requested lifts as a tuple of floats: finite, > 0, increasing."""
    try:
        if isinstance(d_range, str):
            raise ValueError
        d = np.atleast_1d(np.asarray(d_range, dtype=float))
    except (ValueError, TypeError):
        raise ValueError(f"d_range = {d_range!r}: give the lifts d/h as numbers, e.g. "
                         "numpy.linspace(15, 17, 5) (the command line's start:stop:count "
                         "is --d-range)") from None
    if d.size < 1 or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError(f"d_range = {list(np.atleast_1d(d_range))!r}: lifts d/h must be "
                         "finite and > 0")
    if np.any(np.diff(d) <= 0):
        raise ValueError("d_range: the lifts d/h must increase")
    return tuple(float(x) for x in d)


def reported_step(disc, sol, wrinkled, settings, F_axi, analysed=None, near=None) -> Step:
    """The reported Step of a converged Solution of ``disc`` (for an
    axisymmetric state: of the one-point discretisation, spread to disc's),
    with its indicators and the sector pencil's lowest eigenvalue
    (postbuckling.sector).  ``analysed``: (J, SectorSpectrum) at the state
    when at hand (postbuckling.sector.Analyses), else computed; ``near``:
    LU factors near J (``Analyses.factors``: the energy identity's
    preconditioner on a grid of KRYLOV_SIZE unknowns or more, in place of
    J's own LU)."""
    delta = sol.delta
    own = disc if wrinkled else disc.with_theta(1)
    F = force(own, sol.q)
    q = sol.q if wrinkled else spread(disc, sol.q)
    if analysed is None:
        J = jacobian(disc, q, delta)            # at the state: the pencil, and the tangent
        analysed = (J, sector_spectrum(disc, q, delta, J))
    J, sector = analysed
    ind = indicators(own, sol.q, delta, F, J if wrinkled else None, near if wrinkled else None)
    a, p2p = amplitude(disc, q, settings.circle) if wrinkled else (0.0, 0.0)
    v = violations(disc, q, delta)
    R = disc.unpack(q).R
    return Step(float(delta), F, float(F_axi), a, p2p, R.copy(),
                disc.basis.points.copy(), *contact_extremes(disc, q), energy(disc, q, delta),
                int(sol.iterations), ind.energy_gap, ind.radial_tail, ind.angular_tail,
                not ind.failed(settings), bool(wrinkled), v.ok, sector.stable, sector.lowest,
                sector.harmonic, disc.n_in, disc.n_out, disc.n_theta, q)


def _scan_axisymmetric(disc, d_range, events, settings):
    """Axisymmetric states at the requested lifts and on a geometric grid from
    SCAN_START, the first step where det J_1 changes sign (or None), and
    why the scan stopped early ('' when it did not: the edge lifting off).

    One ``natural_path`` from the first lift, the sign of det J_1 a
    ``SignChange`` event (not located here: :func:`locate` converges it).
    The other harmonics of the sector (2m, 3m, ...) are watched too: one that
    goes unstable first (before m) is an Event appended to ``events``, its
    lift located by Brent's method (postbuckling.sector)."""
    one = disc.with_theta(1)
    lifts = sorted(set(d_range) | set(_geometric(SCAN_START, d_range[-1])))
    watch = HarmonicWatch(disc, events, settings)     # one sector Jacobian per state
    change = SignChange("det J_1 changes sign", watch.sign_one, None, stop=True)
    states = []
    try:
        states.append(axisymmetric_branch(one, lifts[:1])[0])
        path = axisymmetric_path(one, lifts[1:], states[0], events=[watch, change],
                                 on_point=lambda p: states.append(p.result))
    except LiftOff as exc:
        return states, None, str(exc)
    except NewtonError as exc:
        return states, None, _unconverged(lifts[0], exc)
    if path.found and path.found[-1].name == change.name:
        a, b = path.found[-1].bracket
        return states + [b.result], (a.result, b.result), ""
    if not path.complete:
        return states, None, _unconverged(path.points[-1].p, path.error)
    return states, None, ""


def _unconverged(delta, exc):
    return (f"the axisymmetric state did not converge beyond d/h = {delta:g} ({exc}); raise "
            "--n-in / --n-out")


def _geometric(lo, hi):
    out = [lo]
    while out[-1] * GROWTH < hi:
        out.append(out[-1] * GROWTH)
    return out


def _onset(disc, path, d_w, settings):
    """(C, p): a = C (d - d_w)^p off the bifurcation, from the two seeds at
    eps = seed, 2 seed: p from their ratio, C = lim a / (d - d_w)^(1/2)
    extrapolated linearly in eps to 0 (None for a subcritical branch)."""
    (d1, a1), (d2, a2) = [(p.delta - d_w, amplitude(disc, p.q, settings.circle)[0])
                          for p in path[:2]]
    if not (d1 > 0 and d2 > 0 and a1 > 0 and a2 > 0):
        return None, None
    p = float(np.log(a2 / a1) / np.log(d2 / d1))
    c1, c2 = a1 / np.sqrt(d1), a2 / np.sqrt(d2)
    return float(2 * c1 - c2), p


@single_threaded
def follow(problem: Problem, m: int, d_range, settings: Settings | None = None, *,
           progress=None, on_step=None, resume: Branch | None = None) -> Branch:
    """Follow the lifted sheet through the m-fold wrinkling bifurcation.

    Parameters
    ----------
    problem : Problem       finite sheet; with friction (tau > 0) the contact
                            region slides everywhere (complete slip): lifts below
                            the slip onset d* are refused unless slip = 'complete'
    m : int                 the number of folds (m-fold symmetric states)
    d_range : increasing lifts d / h at which states are reported
    settings : Settings     resolution and continuation (default DEFAULTS)
    progress : callable(n)  called with the number of requested lifts done
    on_step : callable(Branch)  called with the branch so far after every step
    resume : Branch         a partial branch of the same problem, m, settings and
                            d_range; its steps are kept and its path continued

    Returns
    -------
    Branch.  A path that stops early (the edge lifting off, a touch-down, the
    step falling below min_step) is returned with ``complete`` False and
    ``message`` saying why; bad input raises ValueError.
    """
    settings = DEFAULTS if settings is None else settings
    check_settings(settings)
    if resume is not None and not isinstance(resume, Branch):
        raise TypeError(f"resume = {resume!r}: give the Branch to continue, e.g. "
                        "postbuckling.store.read(path)")
    check_problem(problem, m)
    d_range = check_range(d_range)
    d_star = check_slip(problem, d_range)
    if resume is not None:
        same = (resume.problem == problem and resume.m == m
                and resume.settings == settings and tuple(resume.d_range) == d_range)
        if not same:
            raise ValueError("resume: the stored branch has another problem, m, settings "
                             "or d-range; use the same options (or a new file)")
    disc = discretisation(problem, m, settings)
    one = disc.with_theta(1)
    tick = progress or (lambda n: None)
    steps = list(resume.steps) if resume is not None else []
    path = list(resume.path) if resume is not None else []
    done = {s.d_over_h for s in steps}
    d_w = supercritical = pitchfork = None
    onset = (None, None)

    events = []              # the scan's events again, then the stored path's (resume)

    def _branch(complete, message=""):
        return Branch(problem, m, settings, d_range, d_w, supercritical, pitchfork,
                      onset[0], onset[1], tuple(steps), tuple(path), complete, message,
                      tuple(events))

    def emit(step):
        steps.append(step)
        done.add(step.d_over_h)
        tick(len(done))
        if on_step is not None:
            on_step(_branch(complete=False))

    states, bracket, why = _scan_axisymmetric(disc, d_range, events, settings)
    events += [e for e in (resume.events if resume is not None else ()) if e not in events]
    by_delta = {s.delta: s for s in states}
    cut = None                              # the axisymmetric path is reported below it
    F_axi = {d: force(one, by_delta[d].q) for d in d_range if d in by_delta}
    if bracket is not None:
        try:
            bif = locate(disc, (bracket[0].delta, bracket[1].delta), axi_start=bracket[0])
            _check_onset(bif.delta, d_star, m)
            d_w = cut = bif.delta
        except (NewtonError, RuntimeError) as exc:
            why = (f"the bifurcation in d/h = [{bracket[0].delta:g}, {bracket[1].delta:g}] was "
                   f"not located: {exc}")
            cut, bracket = bracket[0].delta, None          # report the states below it
    for d in d_range:                       # the axisymmetric part of the path
        if d in done or d not in by_delta or (cut is not None and d >= cut):
            continue
        emit(reported_step(disc, by_delta[d], False, settings, F_axi[d]))
    if bracket is None:
        return _branch(not why and len(done) == len(d_range), why)

    # the lifts beyond the scan need the axisymmetric force too; where the
    # axisymmetric sheet's edge lifts off, stage 1 does not follow the branch
    beyond = ""
    rest = [d for d in d_range if d >= d_w and d not in F_axi]

    def record(point):
        if point.p in rest:
            F_axi[point.p] = force(one, point.result.q)
    try:
        if rest:
            tail = axisymmetric_path(one, rest, bracket[1], on_point=record)
            if tail.error is not None:
                raise tail.error
    except (LiftOff, NewtonError) as exc:
        first = min(d for d in rest if d not in F_axi)
        beyond = f"{exc} (the lifts from d/h = {first:g} on are not followed)"
    targets = [d for d in d_range if d >= d_w and d not in done and d in F_axi]
    grid = disc if len(path) < 2 else resume.grid(path[-1])
    G = PathGrid(grid, _primary(bif, grid), settings)
    fresh = len(path) < 2                   # the seeds' segments are searched for lifts first
    if fresh:
        eps = (settings.seed, 2 * settings.seed)
        try:
            s1, s2 = switch(G.correct, bif.q, d_w, G.V, G.row, eps)
        except NewtonError as exc:
            return _branch(False, f"branch switching failed (eps = {eps[0]:g}, {eps[1]:g} h): "
                                  f"{exc}")
        path = [G.path_point(s1), G.path_point(s2)]
    p1, p2 = path[0], path[1]
    pitchfork = float((p2.delta - p1.delta) / (p2.epsilon ** 2 - p1.epsilon ** 2))
    supercritical = pitchfork > 0
    onset = _onset(disc, path, d_w, settings) if supercritical else (None, None)

    def report(G, p):
        return reported_step(G.disc, p.result, True, settings, F_axi[p.p], G.analyses(p),
                             G.analyses.factors())
    done_all, message = follow_path(G, path, targets, report, emit, events, settings,
                                    lambda fine: _primary(bif, fine),
                                    (d_w, bif.q, disc) if fresh else None)
    message = message or beyond
    return _branch(done_all and not message, message)


def follow_path(G, path: list, targets, report, emit, events: list, settings, mode_on,
                origin=None, largest_n_theta=None) -> tuple:
    """Pseudo-arclength along a wrinkled branch from its last two path points,
    reporting the requested lifts, with adaptive resolution.

    Parameters
    ----------
    G : PathGrid            the grid of path[-2:]
    path : list of PathPoint  the path so far; every accepted point is appended
                            (on its own grid)
    targets : the lifts d/h to report (those already reported left out)
    report : callable(G, p) -> Step  the Step at a crossed target (p: the
                            converged Point at that lift, on G)
    emit : callable(Step)   a reported Step that met its tolerances, or that
                            may not grow its grid further
    events : list           the sector watch's Events (appended)
    settings : Settings     tolerances, continuation, the largest grid
    mode_on : callable(Discretisation) -> V  the branch's amplitude mode on
                            another grid (PathGrid's V)
    origin : (delta, q, disc) or None  the bifurcation the path starts from,
                            when path holds only its two seeds: the segments
                            origin -> seed 1 -> seed 2 are searched for targets
                            first
    largest_n_theta : int or None  the largest n_theta (None: the settings')

    A reported step that misses a tolerance is not emitted: the path's last
    two points are moved onto the finer grid that the indicators ask for
    (``_grown``; between targets the coefficient tails alone, ``_outgrown``)
    and the pass starts again there; when they cannot be moved (Newton
    fails), the grid is kept fixed from then on and unresolved steps are
    emitted as they are.  A lift whose energy identity alone failed, and
    failed again after a radial growth without falling below IDENTITY_FALL
    of itself, grows its angular grid next (:func:`angular_next`).

    Returns
    -------
    (done, message) : every target reached; why the path stopped ('' when
    it did not).
    """
    fixed = False                           # the grid may no longer grow
    seeds = []
    if origin is not None:
        d0, q0, disc0 = origin
        a, b = (Point(x.delta, x.q) for x in path[:2])
        start = q0 if G.disc == disc0 else transfer(disc0, q0, G.disc)
        seeds = [(Point(d0, start), a), (a, b)]
    reported = set()
    identities = {}                         # lift -> (identity, grid) where it alone failed
    while True:
        finer = []                          # the grid this pass hands over to

        def land(p, G=G):
            if finer:                       # the pass ends: redone on the finer grid
                return
            step = report(G, p)
            ind = Indicators(step.energy_gap, step.radial_tail, step.angular_tail)
            angular = angular_next(ind, identities.get(p.p), G.disc, settings)
            if identity_alone(ind, settings):
                identities[p.p] = (ind.energy_gap, G.disc)
            grown = None if step.converged or fixed else _grown(
                G.disc, step.q, ind, settings, None, largest_n_theta, angular)
            if grown is not None:
                finer.append(grown)
                return
            reported.add(p.p)
            emit(step)

        crossings = Crossings([d for d in targets if d not in reported], G.at, land,
                              label="d/h")
        for a, b in seeds:                  # the lifts between the origin and the second seed
            hit = crossings(a, b)
            if hit is not None:
                return False, hit.message
            if finer:
                break
        if not finer:
            seeds = []

            def hand_over(a, b):
                return Found("finer grid", b.p, None, "", True) if finer else None

            def outgrown(a, b, G=G):
                # between reported lifts the grid follows the lift by the tails,
                # which are cheap at every point (the energy identity is not)
                if not finer and not fixed:
                    grown = _outgrown(G.disc, b.x, settings, largest_n_theta)
                    if grown is not None:
                        finer.append(grown)     # the pass ends there (hand_over)
                return None

            a, b = (Point(x.delta, x.q) for x in path[-2:])
            metric = G.projection(b.x)
            found = arclength(G.correct, a, b, metric, step=settings.step,
                              min_step=settings.min_step, max_steps=settings.max_steps,
                              easy=EASY, events=[Stop(G.contact_ok), G.watch(events, metric),
                                                 outgrown, crossings, hand_over],
                              done=lambda: crossings.done, aim=crossings.aim,
                              on_point=lambda p, G=G: path.append(G.path_point(p)),
                              label="d/h")
            if not finer:
                break
        H = PathGrid(finer[0], mode_on(finer[0]), settings)
        try:                                # the last two points on the finer grid
            moved = [H.onto(G.disc, x) for x in path[-2:]]
        except NewtonError:                 # too far from resolved to move: go on as is
            fixed = True
            continue
        path.extend(H.path_point(x) for x in moved)
        if seeds:
            seeds = [(Point(d0, transfer(disc0, q0, H.disc)), moved[0]), (moved[0], moved[1])]
        G = H
    message = found.message
    if not found.complete and "min_step" in message and G.lift_off:
        message = G.lift_off[-1]
    return crossings.done, message


#: an energy identity that fails with its tails met, and after a radial
#: growth of the grid stays above this fraction of what it was, is limited
#: by the angular grid: the next growth is angular.  Measured at the
#: example's 30 h (docs/postbuckling.md section 5, "The 30 h step"): 1.25e-3
#: on (80, 30, 40), 1.39e-3 on (128, 57, 40), and 2.6e-5, 1.9e-5 on (96, 36,
#: 56), (96, 36, 64); a radial growth that is what the identity needs divides
#: it by about 17 (the axisymmetric state at 12 h: 2e-3 at n_in = 40, 5e-6 at
#: 64; tests/test_postbuckling_continuation.py)
IDENTITY_FALL = 0.5


def identity_alone(ind: Indicators, settings) -> bool:
    """The energy identity is the only indicator above its tolerance."""
    return [name for name, *_ in ind.failed(settings)] == ["energy_gap"]


def angular_next(ind: Indicators, before, disc, settings) -> bool:
    """Whether the identity that alone fails on ``disc`` asks for angular
    points: ``before`` = (identity, grid) of the same lift where it last
    failed alone, on a coarser grid (None: not yet), the growth since then
    radial (n_in grew, n_theta did not), and the identity not below
    IDENTITY_FALL of it."""
    if before is None or not identity_alone(ind, settings):
        return False
    gap, coarse = before
    return (disc.n_in > coarse.n_in and disc.n_theta == coarse.n_theta
            and ind.energy_gap > IDENTITY_FALL * gap)


#: adaptive resolution aims the predicted tail at this fraction of tail_tol
#: (the fit's error and the sharpening of the state ahead of the step)
AIM = 0.1
#: and grows a grid by at most these in one pass (n_theta + , n_in x)
MOST_HARMONICS, MOST_RADIAL = 6, 1.5


def _grown(disc, q, ind: Indicators, settings, sp=None, largest_n_theta=None,
           angular: bool = False):
    """The finer grid for an unresolved wrinkled state q with indicators
    ``ind`` (None when it may not grow; ``sp``: its :func:`spectra`, if at
    hand), within Settings.largest_n_theta, largest_n_in:

    * the angular tail: n_theta to where the decay of the harmonics puts the
      last one at AIM tail_tol (postbuckling.indicators.length_for), at
      least + 2 and at most + MOST_HARMONICS;
    * the radial tail: n_in (and n_out) to where the Chebyshev decay puts
      the last rows at AIM tail_tol, at least x 5/4 and at most x
      MOST_RADIAL;
    * an energy identity whose tails are met: n_in and n_out x 5/4 (the
      decay does not say how far); with ``angular`` (the last radial growth
      did not lower it: :func:`angular_next`), or when n_in is at its
      largest, n_theta + max(2, n_theta / 4).

    ``largest_n_theta``: the largest n_theta instead of the settings' (the sector
    of a divisor of m holds the same resolution in more points)."""
    failed = {name for name, *_ in ind.failed(settings)}
    t_max = settings.largest_n_theta if largest_n_theta is None else largest_n_theta
    i_max = settings.largest_n_in
    n_in, n_out, n_theta = disc.n_in, disc.n_out, disc.n_theta
    sp = spectra(disc, q) if sp is None else sp
    aim = AIM * settings.tail_tol

    def radial(n, spectrum, most):
        want = (length_for(spectrum, aim) or 0) if "radial_tail" in failed else 0
        return min(max(want, 5 * n // 4), int(MOST_RADIAL * n), most)
    if "angular_tail" in failed and n_theta < t_max:
        want = length_for(sp.angular, aim) or 0
        n_theta = min(max(want, n_theta + 2), n_theta + MOST_HARMONICS, t_max)
    elif failed - {"angular_tail"} and n_in < i_max and not (angular and n_theta < t_max):
        n_in = radial(n_in, sp.lifted, i_max)
        n_out = radial(n_out, sp.flat, LIMITS["n_out"][1])
    elif failed and n_theta < t_max:
        n_theta = min(n_theta + max(2, n_theta // 4), t_max)
    else:
        return None
    return Discretisation(disc.problem, disc.m, n_in, n_out, n_theta, disc.dealias)


def _outgrown(disc, q, settings, largest_n_theta=None):
    """The finer grid for a path point whose coefficient tails miss
    Settings.tail_tol (:func:`_grown`; its energy identity is not computed),
    or None (tails met, or no growth left)."""
    sp = spectra(disc, q)
    ind = Indicators(0.0, *sp.tails())
    return _grown(disc, q, ind, settings, sp, largest_n_theta) if ind.failed(settings) else None


def _primary(bif, disc) -> np.ndarray:
    """The primary bifurcation's mode (harmonic m, its radial profiles) in
    the unknowns of ``disc``."""
    return harmonic_columns(disc) @ _mode_on(bif.disc, bif.mode, disc)


class PathGrid:
    """What a wrinkled path needs on one grid: the bifurcating mode V and the
    amplitude row eps = W's projection on it, the projection of the
    arclength, the corrector (a LiftOff of a trial step is a failed step,
    remembered for the message), the fixed-lift solve, the contact check.
    On a grid of ``postbuckling.newton.KRYLOV_SIZE`` unknowns or more the
    corrector and the solve start on the factors of the newest state the
    sector watch analysed (GMRES preconditioned by them).
    (postbuckling.switching follows a secondary branch with it too.)"""

    def __init__(self, disc, V, settings):
        self.disc, self.settings = disc, settings
        self.V = V
        n_w = disc.sizes[0]
        self.row = np.zeros(disc.size)    # eps: W's projection on the mode (in h)
        self.row[:n_w] = self.V[:n_w] / (self.V[:n_w] @ self.V[:n_w])
        self.observables = np.vstack([np.zeros(disc.size), self.row])   # delta, eps
        self.raw = corrector(disc, settings.tol, settings.max_iter)
        self.lift_off = []
        self.analyses = Analyses(disc)    # J and the sector spectrum, once per state

    def correct(self, q, delta, row_q, row_delta, target):
        try:
            return self.raw(q, delta, row_q, row_delta, target, factors=self.analyses.factors())
        except LiftOff as exc:            # a converged state beyond the edge: the step is
            self.lift_off.append(str(exc))  # too long, or the sheet lifts off (said at the end)
            raise NewtonError(str(exc)) from None

    def at(self, guess, d):
        factors = self.analyses.factors() if krylov(self.disc) else None
        sol = solve(self.disc, guess, d, self.settings.tol, self.settings.max_iter, factors)
        return Point(sol.delta, sol.q, sol)

    def contact_ok(self, p):
        v = violations(self.disc, p.x, p.p)
        return "" if v.ok else f"contact conditions fail near d/h = {p.p:.4g}: {v.describe()}"

    def projection(self, q) -> Projection:
        """The arclength's coordinates: (delta, eps) and the state scaled
        field by field by its size at q, weighted by
        Settings.state_weight (pathfollow.Projection):

            c(q, delta) = (delta, eps(q), theta q / |q_field|).

        The state's part lets the path turn at a fold whose critical mode
        eps does not see (tests/test_pathfollow.py, a fold hidden from the
        observables; docs/postbuckling.md section 4, item 4)."""
        theta = self.settings.state_weight
        return Projection(self.observables, np.array([1.0, 0.0]),
                          theta / unknown_sizes(self.disc, q) if theta else None)

    def watch(self, events, projection):
        return SectorWatch(self.disc, self.correct, projection, self.row, events,
                           self.settings, self.analyses)

    def path_point(self, p) -> PathPoint:
        d = self.disc
        return PathPoint(p.p, float(self.row @ p.x), p.x, d.n_in, d.n_out, d.n_theta)

    def onto(self, coarse, x: PathPoint) -> Point:
        """The path point x of the grid ``coarse`` corrected on this grid: its
        interpolant, then the bordered corrector at its amplitude (lift free)."""
        q = transfer(coarse, x.q, self.disc)
        return self.correct(q, x.delta, self.row, 0.0, float(self.row @ q))


def _mode_on(disc, mode, fine) -> np.ndarray:
    """The radial profiles of the bifurcating mode (W, Phi_in, Phi_out, R) on
    another grid's radial points."""
    i, o = disc.n_in, disc.n_out
    S_in = chebyshev.interp(i, chebyshev.nodes(fine.n_in))
    S_out = chebyshev.interp(o, chebyshev.nodes(fine.n_out))
    return np.concatenate([S_in @ mode[:i], S_in @ mode[i:2 * i], S_out @ mode[2 * i:2 * i + o],
                           mode[2 * i + o:]])
