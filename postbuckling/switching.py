"""Onto the secondary branch: period doubling of the m-fold wrinkled state.

A secondary bifurcation in Bloch block j = m/2 (m even; :mod:`postbuckling.
secondary`) sends the m-fold state towards a state whose neighbouring folds
differ: the harmonics 3, 9, ... of a 6-fold state, every other fold growing
at the expense of the next.  That state is m/2-fold, and so is the m-fold
state (every m-fold state is m'-fold for each divisor m' of m), so both
live in the mirror-symmetric sector of m/2 with twice the angular points
(:func:`postbuckling.refine.transfer`, exact in theta).  There block m/2's
modes that are even about theta = 0 are the odd harmonics of the m/2
sector, and the sector pencil of :mod:`postbuckling.sector` holds them
beside block 0's (measured on the 6-fold state of a/l_g = 20 at d/h = 16.4:
the 3-fold sector's lowest eigenvalues 0.0128339 and 0.640053 are block 3's
to 1e-8).  The modes even about the other mirror line, theta = pi/m, are
those of the state turned by pi/m (``rotate``).

:func:`follow_secondary` (docs/postbuckling.md section 7):

1. on the m/2 sector, the parity whose lowest eigenvalue changes sign
   across the event's bracket (a harmonic k m/2 with k odd), unless given;
2. the lift located by Brent's method on that eigenvalue, each state a
   Newton solve at fixed lift on the parent's sector (where J is regular:
   on the m/2 sector it is singular at d_s, and Newton's updates pick up
   the critical mode) from the interpolated steps, then transferred;
3. branch switching along the critical mode V: states at amplitudes
   eps = seed, 2 seed with the lift free (eps = W's projection on V's W, in
   h), delta - d_s = kappa eps^2 (kappa > 0: supercritical, the new branch
   goes on up in d; < 0: subcritical, it turns back below d_s and the
   m-fold sheet jumps at d_s);
4. pseudo-arclength on the m/2 sector with the sector watch (a fold ends the
   path), steps reported at the requested lifts as :class:`~postbuckling.
   branch.Step` (amplitude: the harmonic m/2, the period doubling's own).

The grid starts at the parent's finer step with twice its angular points
and adapts along the new branch as ``follow``'s does (postbuckling.
continuation.follow_path), up to the parent's largest n_in and twice its
largest n_theta; the steps carry the indicators, so an unresolved state
says so.  Block j with
2 j != m needs the whole disk (or the sector of gcd(j, m)-fold symmetry,
which for j = 1 is the whole disk): refused by name.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from harness.blas import single_threaded
from pathfollow import bracketed_root, switch

from .axisymmetric import axisymmetric_branch
from .branch import Branch
from .continuation import PathGrid, follow_path, reported_step
from .fvk import Discretisation
from .newton import LiftOff, NewtonError, solve
from .observables import force
from .refine import transfer
from .secondary import BranchStability, Secondary, bracket_states, sign_changes, stabilities
from .sector import sector_spectrum

__all__ = ["SecondaryBranch", "follow_secondary", "with_stability", "check", "check_resume",
           "half_sector", "largest_n_theta", "XTOL"]

#: the tolerance in d/h of the located secondary bifurcation
XTOL = 1e-7


@dataclass(frozen=True)
class SecondaryBranch:
    """The branch born at a period-doubling secondary bifurcation.

    m : the parent's folds;  symmetry : m / 2, the new branch's
    rotate : the mode is even about theta = pi / m of the parent (True) or
        about theta = 0 (False)
    d_over_h : the located lift of the bifurcation
    harmonic : k m/2 (k odd), the dominant harmonic of the critical mode's W
    pitchfork : kappa of delta - d_s = kappa eps^2 (eps in h)
    supercritical : kappa > 0
    steps : the reported Steps (each on its own grid of the m/2 sector)
    events : the sector watch's Events on the new branch
    complete : every requested lift was reached;  message : why not
    grid : the m/2 sector's Discretisation where the branch starts (the
        steps carry their own grids: the resolution adapts as ``follow``'s,
        up to :func:`largest_n_theta` and the parent's largest n_in)
    settings : the parent branch's Settings (tolerances, continuation)
    d_range : the requested lifts
    mode : the critical mode at d_s on ``grid`` (the amplitude coordinate
        eps is W's projection on its W)
    bloch : the new branch's own Bloch stability (blocks j = 0 ..
        floor(m/4) of the m/2-fold state; :func:`with_stability`), or None
    path : the arclength points (postbuckling.branch.PathPoint; ``resume``
        continues from the last two)
    """

    m: int
    symmetry: int
    rotate: bool
    d_over_h: float
    harmonic: int
    pitchfork: float
    supercritical: bool
    steps: tuple
    events: tuple
    complete: bool
    message: str
    grid: Discretisation
    settings: object
    d_range: tuple
    mode: np.ndarray = field(repr=False)
    bloch: object = None
    path: tuple = ()

    def __post_init__(self):
        mode = np.array(self.mode, dtype=float)
        mode.setflags(write=False)
        object.__setattr__(self, "mode", mode)

    def as_branch(self) -> Branch:
        """The new branch as a :class:`~postbuckling.branch.Branch` of m/2
        folds (its steps, path, events and Bloch stability; no primary
        bifurcation in it), for what reads stored states (``stability
        --branch``)."""
        return Branch(self.grid.problem, self.symmetry, self.settings, self.d_range, None,
                      None, None, None, None, self.steps, self.path, self.complete,
                      self.message, self.events, self.bloch)

    def to_dict(self) -> dict:
        d = {"m": self.m, "symmetry": self.symmetry, "rotate": self.rotate,
             "d_over_h": self.d_over_h, "harmonic": self.harmonic,
             "pitchfork": self.pitchfork, "supercritical": self.supercritical,
             "steps": [s.to_dict() for s in self.steps],
             "events": [e.to_dict() for e in self.events], "complete": self.complete,
             "message": self.message,
             "grid": [self.grid.n_in, self.grid.n_out, self.grid.n_theta]}
        if self.bloch is not None:
            d["bloch"] = self.bloch.to_dict()
        return d


@single_threaded
def with_stability(sb: SecondaryBranch, k: int = 6, backend: str = "scipy",
                   progress=None) -> SecondaryBranch:
    """``sb`` with its own Bloch stability: the m/2-fold state of every step
    against every angular perturbation, blocks j = 0 .. floor(m/4) of its
    symmetry (postbuckling.spectra.verdicts on each step's grid), and the
    sign changes between steps (postbuckling.secondary.Secondary, bracketed
    by the steps, not located)."""
    as_branch = sb.as_branch()
    steps = stabilities([(as_branch.grid(s), s) for s in sb.steps], k, backend, progress)
    return replace(sb, bloch=BranchStability(k, backend, steps, sign_changes(steps)))


def half_sector(disc: Discretisation, n_theta: int | None = None) -> Discretisation:
    """The grid of the m/2 sector: the same radial grid and ``n_theta``
    angular points (default twice disc's: the same resolution over twice the
    angle; fewer would not hold the m-fold state exactly)."""
    if disc.m % 2:
        raise ValueError(f"m = {disc.m}: period doubling needs an even number of folds")
    n = 2 * disc.n_theta if n_theta is None else n_theta
    if isinstance(n, bool) or not (isinstance(n, (int, np.integer)) or
                                   (isinstance(n, float) and n.is_integer())) \
            or n < 2 * disc.n_theta:
        raise ValueError(f"n_theta = {n_theta!r}: the m/2 sector needs at least twice the "
                         f"parent's angular points ({2 * disc.n_theta}) to hold its state")
    return Discretisation(disc.problem, disc.m // 2, disc.n_in, disc.n_out, int(n), disc.dealias)


def check(branch: Branch, event: Secondary, n_theta: int | None = None) -> Discretisation:
    """Refuse, by name and before computing, what :func:`follow_secondary`
    does not follow; the m/2 sector's grid otherwise."""
    if not isinstance(event, Secondary):
        raise TypeError("event must be a postbuckling.secondary.Secondary (Branch.bloch."
                        "secondary after follow(..., stability) or secondary.along)")
    if 2 * event.bloch != branch.m:
        raise ValueError(f"the event is in Bloch block j = {event.bloch} of the {branch.m}-fold "
                         f"branch: only period doubling (j = m/2 = {branch.m / 2:g}) is "
                         "followed; j = 1 needs the whole disk, which the sector solver is not")
    if event.kind != "loses":
        raise ValueError(f"the event regains stability (kind = {event.kind!r}): follow the "
                         "branch born where block j = m/2 loses it")
    return half_sector(bracket_states(branch, event)[0], n_theta)


def _odd(disc, q, d):
    """(value, harmonic, mode) of the eigenvalue nearest zero among the odd
    harmonics (2k + 1) m' of the m' = m/2 sector (block m/2's), or None."""
    s = sector_spectrum(disc, q, d)
    odd = [i for i, h in enumerate(s.harmonics) if h % (2 * disc.m)]
    if not odd:
        return None
    i = min(odd, key=lambda i: abs(s.values[i]))
    return s.values[i], s.harmonics[i], s.modes[:, i]


def check_resume(resume, branch: Branch, event: Secondary, d_range, rotate: bool | None = None,
                 n_theta: int | None = None) -> None:
    """Refuse, by name and before computing, a ``resume`` of
    :func:`follow_secondary` that is not this doubling of this branch on this
    grid, with these settings and requested lifts."""
    disc = check(branch, event, n_theta)
    d_range = tuple(float(d) for d in d_range)
    if not isinstance(resume, SecondaryBranch):
        raise TypeError(f"resume = {resume!r}: give the SecondaryBranch to continue, e.g. "
                        "postbuckling.store.read_secondary(path)")
    same = (resume.m == branch.m and resume.grid == disc and resume.settings == branch.settings
            and tuple(resume.d_range) == d_range
            and event.bracket[0] <= resume.d_over_h <= event.bracket[1])
    if not same:
        raise ValueError("resume: the stored branch doubles another branch, or has another "
                         "grid, settings or d-range; use the same --branch and options (or a "
                         "new file)")
    if rotate is not None and rotate != resume.rotate:
        raise ValueError(f"resume: the stored branch keeps the mirror line "
                         f"{'theta = pi/m' if resume.rotate else 'theta = 0'}; drop --mirror "
                         "or give that one")
    if len(resume.path) < 2:
        raise ValueError("resume: the stored branch has fewer than two path points; start it "
                         "again (a new file)")


@single_threaded
def follow_secondary(branch: Branch, event: Secondary, d_range, *, rotate: bool | None = None,
                     n_theta: int | None = None, progress=None, on_step=None,
                     resume: SecondaryBranch | None = None) -> SecondaryBranch:
    """Locate the period-doubling bifurcation ``event`` of ``branch`` on the
    m/2 sector, switch onto the branch it starts and follow it through the
    lifts ``d_range`` (module docstring).

    Parameters
    ----------
    branch, event : the parent branch and its loss of stability in block m/2
    d_range : increasing lifts d / h at which the new branch is reported
    rotate : the mode's mirror line (None: the one whose eigenvalue changes
        sign across the bracket)
    n_theta : the m/2 sector's angular points (:func:`half_sector`)
    progress : callable(n), after each reported step
    on_step : callable(SecondaryBranch), the branch so far after each step
    resume : a partial SecondaryBranch of the same doubling, grid, settings
        and d_range: its located bifurcation, mode and steps are kept and its
        path continued (nothing is located again)
    """
    disc = check(branch, event, n_theta)
    settings = branch.settings
    d_range = tuple(float(d) for d in d_range)
    if resume is not None:
        check_resume(resume, branch, event, d_range, rotate, n_theta)
        turn, d_s, harmonic, kappa, mode = (resume.rotate, resume.d_over_h, resume.harmonic,
                                            resume.pitchfork, resume.mode)
    else:
        turn, d_s, q_s, harmonic, mode = _located(branch, event, disc, rotate)
    seeded = resume is None
    if seeded:
        G = PathGrid(disc, mode, settings)
        eps = (settings.seed, 2 * settings.seed)
        s1, s2 = switch(G.correct, q_s, d_s, G.V, G.row, eps)
        kappa = float((s2.p - s1.p) / (eps[1] ** 2 - eps[0] ** 2))
        path = [G.path_point(s1), G.path_point(s2)]
    else:
        path = list(resume.path)
        last = resume.as_branch().grid(path[-1])
        G = PathGrid(last, transfer(disc, mode, last), settings)

    one = disc.with_theta(1)
    steps = list(resume.steps) if resume is not None else []
    events = list(resume.events) if resume is not None else []
    tick = progress or (lambda n: None)
    done = {s.d_over_h for s in steps}
    targets = [d for d in d_range if d not in done]
    F_axi = {}                  # the axisymmetric force at every target: one path

    def partial(complete, message=""):
        return SecondaryBranch(branch.m, disc.m, turn, d_s, harmonic, kappa, kappa > 0,
                               tuple(sorted(steps, key=lambda s: s.d_over_h)), tuple(events),
                               complete, message, disc, settings, d_range, mode,
                               path=tuple(path))

    def report(G, p):
        if not F_axi:
            F_axi.update((x.delta, force(one, x.q))
                         for x in axisymmetric_branch(one, sorted(targets)))
        return reported_step(G.disc, p.result, True, settings, F_axi[p.p], G.analyses(p),
                             G.analyses.factors())

    def emit(step):
        steps.append(step)
        tick(len(steps))
        if on_step is not None:
            on_step(partial(False))
    try:
        complete, message = follow_path(
            G, path, targets, report, emit, events, settings,
            lambda fine: transfer(disc, mode, fine), (d_s, q_s, disc) if seeded else None,
            largest_n_theta=largest_n_theta(branch, disc))
    except (NewtonError, LiftOff) as exc:
        complete, message = False, str(exc)
    return partial(complete and not message, message)


def largest_n_theta(branch: Branch, disc: Discretisation) -> int:
    """The largest n_theta of the m/2 sector ``disc``: the parent's largest
    in twice the points (the same resolution over twice the angle), at least
    disc's own."""
    return max(branch.m // disc.m * branch.settings.largest_n_theta, disc.n_theta)


def _located(branch: Branch, event: Secondary, disc: Discretisation, rotate):
    """(rotate, d_s, q_s, harmonic, mode): the mirror parity whose odd
    harmonics change sign across the event's bracket, the bifurcation located
    there by Brent's method on that eigenvalue (module docstring, 1-2), the
    m-fold state at d_s on the m/2 sector and its critical mode."""
    settings = branch.settings
    lo, hi = event.bracket
    parent, pa, pb = bracket_states(branch, event)
    ends = {}
    for turn in ((False, True) if rotate is None else (rotate,)):
        sa, sb = (_odd(disc, transfer(parent, q, disc, rotate=turn), d)
                  for q, d in ((pa, lo), (pb, hi)))
        if sa is not None and sb is not None and sa[0] > 0 >= sb[0]:
            ends[turn] = True
    if len(ends) != 1:
        raise ValueError(f"between d/h = {lo:g} and {hi:g} the {disc.m}-fold sector's odd "
                         f"harmonics change sign in {len(ends)} mirror parities (rotate = "
                         f"{rotate}): give rotate, or refine the bracket")
    turn = next(iter(ends))

    def state(d):
        """The m-fold state at d on the m/2 sector: solved on the parent's
        sector, where J is regular (on the m/2 sector it is singular at d_s,
        and Newton's updates pick up the critical mode there)."""
        q = solve(parent, pa + (d - lo) / (hi - lo) * (pb - pa), d, settings.tol,
                  settings.max_iter).q
        return transfer(parent, q, disc, rotate=turn)

    def g(d):
        s = _odd(disc, state(d), d)
        if s is None:
            raise NewtonError(f"at d/h = {d:g} no odd harmonic is among the modes found")
        return s[0]
    d_s = float(bracketed_root(g, lo, hi, xtol=XTOL * hi).x)
    q_s = state(d_s)
    _, harmonic, mode = _odd(disc, q_s, d_s)
    return turn, d_s, q_s, harmonic, mode
