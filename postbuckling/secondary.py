"""Bloch stability along a followed branch, and the secondary bifurcations it shows.

For every reported step of a :class:`~postbuckling.branch.Branch` the
verdicts of :mod:`postbuckling.spectra` (each block's lowest eigenvalue,
its harmonic, the rotation's eigenvalue); between two consecutive wrinkled
steps, a block whose lowest eigenvalue changes sign is a secondary
bifurcation into the harmonics of that block: it is reported with the
bracket of reported lifts, the block j, the harmonic of the critical mode
(at the step where the eigenvalue is negative), whether stability is lost
or regained, and whether every block is positive after it.  Its lift is
located (:func:`locate`): Brent's method on the block's lowest eigenvalue
along the branch between the two steps, each state a Newton solve at fixed
lift from the secant between the steps' states (``located`` True); where a
Newton solve fails or leaves the wrinkled branch the lift is the zero of the
eigenvalue's linear interpolant between the steps (``located`` False).  Crossings
on the axisymmetric part of the branch are the primary thresholds d_w(m')
of the linear toolkit, not secondary bifurcations, and are not listed
(docs/postbuckling.md section 7).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from pathfollow import bracketed_root

from .branch import Branch
from .newton import LiftOff, NewtonError, solve
from .observables import amplitude
from .refine import transfer
from .spectra import BlockVerdict, verdicts

__all__ = ["StepStability", "Secondary", "BranchStability", "stabilities", "sign_changes",
           "along", "locate", "bracket_states", "SECONDARY_KINDS", "XTOL"]

#: the tolerance in d/h of a located secondary bifurcation
XTOL = 1e-6

SECONDARY_KINDS = ("loses", "regains")


@dataclass(frozen=True)
class StepStability:
    """The Bloch verdicts of one reported step (blocks j = 0 .. floor(m/2))."""

    d_over_h: float
    wrinkled: bool
    blocks: tuple

    @property
    def stable(self) -> bool:
        return all(b.stable for b in self.blocks)

    def to_dict(self) -> dict:
        return {"d_over_h": self.d_over_h, "wrinkled": self.wrinkled, "stable": self.stable,
                "bloch_min": [b.lowest for b in self.blocks],
                "bloch_harmonic": [b.harmonic for b in self.blocks],
                "rotation": self.blocks[0].rotation if self.blocks else None,
                "blocks": [b.to_dict() for b in self.blocks]}

    @classmethod
    def from_dict(cls, d: dict) -> "StepStability":
        return cls(float(d["d_over_h"]), bool(d["wrinkled"]),
                   tuple(BlockVerdict(b["j"], tuple(b["values"]), b["lowest"], b["harmonic"],
                                      b["imaginary"], b["rotation"],
                                      None if b.get("mode_tails") is None
                                      else tuple(b["mode_tails"])) for b in d["blocks"]))


@dataclass(frozen=True)
class Secondary:
    """A sign change of block ``bloch``'s lowest eigenvalue between two
    wrinkled steps (module docstring)."""

    d_over_h: float
    bracket: tuple
    bloch: int
    harmonic: int
    kind: str
    stable_after: bool
    first: bool
    located: bool = False

    def __post_init__(self):
        if self.kind not in SECONDARY_KINDS:
            raise ValueError(f"Secondary.kind = {self.kind!r}: one of {SECONDARY_KINDS}")

    def describe(self, m: int) -> str:
        lo, hi = self.bracket
        what = "loses stability" if self.kind == "loses" else "regains stability"
        where = (f"at d/h = {self.d_over_h:.6g}" if self.located else
                 f"between d/h = {lo:g} and {hi:g} (~{self.d_over_h:.4g} by interpolation: "
                 "not located)")
        return (f"the {m}-fold branch {what} in Bloch block j = {self.bloch} (harmonic "
                f"{self.harmonic}) {where}{'; the first loss' if self.first else ''}; "
                f"{'stable' if self.stable_after else 'unstable'} after the step at "
                f"d/h = {hi:g}")

    def to_dict(self) -> dict:
        return {"d_over_h": self.d_over_h, "bracket": list(self.bracket), "bloch": self.bloch,
                "harmonic": self.harmonic, "kind": self.kind,
                "stable_after": self.stable_after, "first": self.first,
                "located": self.located}

    @classmethod
    def from_dict(cls, d: dict) -> "Secondary":
        return cls(float(d["d_over_h"]), tuple(d["bracket"]), int(d["bloch"]),
                   int(d["harmonic"]), d["kind"], bool(d["stable_after"]), bool(d["first"]),
                   bool(d.get("located", False)))


@dataclass(frozen=True)
class BranchStability:
    """The Bloch verdicts of every reported step and the secondary
    bifurcations between them; ``k`` eigenvalues per block, ``backend``."""

    k: int
    backend: str
    steps: tuple
    secondary: tuple

    def to_dict(self) -> dict:
        return {"k": self.k, "backend": self.backend,
                "steps": [s.to_dict() for s in self.steps],
                "secondary": [s.to_dict() for s in self.secondary]}

    @classmethod
    def from_dict(cls, d: dict) -> "BranchStability":
        return cls(int(d["k"]), d["backend"],
                   tuple(StepStability.from_dict(s) for s in d["steps"]),
                   tuple(Secondary.from_dict(s) for s in d["secondary"]))


def sign_changes(steps) -> tuple:
    """The :class:`Secondary` events between consecutive wrinkled steps
    (StepStability) where a block's lowest eigenvalue changes sign, each
    placed by linear interpolation in its bracket (not located)."""
    out, lost = [], False
    for a, b in zip(steps, steps[1:]):
        if not (a.wrinkled and b.wrinkled):
            continue
        for va, vb in zip(a.blocks, b.blocks):
            if (va.lowest > 0) == (vb.lowest > 0):
                continue
            kind = "loses" if vb.lowest <= 0 else "regains"
            t = va.lowest / (va.lowest - vb.lowest)
            d = a.d_over_h + t * (b.d_over_h - a.d_over_h)
            harmonic = vb.harmonic if kind == "loses" else va.harmonic
            first = kind == "loses" and not lost
            lost = lost or kind == "loses"
            out.append(Secondary(float(d), (a.d_over_h, b.d_over_h), va.j, harmonic, kind,
                                 b.stable, first))
    return tuple(out)


def bracket_states(branch: Branch, event: Secondary) -> tuple:
    """(disc, qa, qb): the grid of the event bracket's finer step and the two
    steps' states on it."""
    by_lift = {s.d_over_h: s for s in branch.steps}
    a, b = (by_lift[d] for d in event.bracket)
    grid = max((a, b), key=lambda s: (s.n_theta, s.n_in))
    disc = branch.grid(grid)
    qa, qb = (transfer(branch.grid(s), s.q, disc) if s is not grid else s.q for s in (a, b))
    return disc, qa, qb


def locate(branch: Branch, event: Secondary, k: int = 6, backend: str = "scipy",
           xtol: float = XTOL) -> Secondary:
    """The event with its lift located (module docstring); the event as it
    was (``located`` False) where a state in the bracket cannot be solved."""
    lo, hi = event.bracket
    disc, qa, qb = bracket_states(branch, event)
    circle = branch.settings.circle
    floor = 0.5 * min(amplitude(disc, qa, circle)[0], amplitude(disc, qb, circle)[0])

    def lowest(d):
        guess = qa + (d - lo) / (hi - lo) * (qb - qa)
        sol = solve(disc, guess, d)
        if amplitude(disc, sol.q, circle)[0] < floor:
            raise NewtonError(f"the state at d/h = {d:g} left the wrinkled branch")
        return verdicts(disc, sol.q, d, k, backend, blocks=(event.bloch,))[0].lowest

    try:
        root = bracketed_root(lowest, lo, hi, xtol=xtol)
    except (NewtonError, LiftOff, ValueError):
        return event
    return replace(event, d_over_h=float(root.x), located=True)


def stabilities(states, k: int = 6, backend: str = "scipy", progress=None) -> tuple:
    """The :class:`StepStability` of each (disc, Step) of ``states``, the
    step's state on its grid ``disc`` (``progress(n)`` after each)."""
    tick = progress or (lambda n: None)
    out = []
    for i, (disc, s) in enumerate(states):
        out.append(StepStability(s.d_over_h, s.wrinkled, verdicts(disc, s.q, s.d_over_h, k,
                                                                  backend)))
        tick(i + 1)
    return tuple(out)


def along(branch: Branch, k: int = 6, backend: str = "scipy", progress=None,
          locating: bool = True) -> BranchStability:
    """The Bloch verdicts of every step of ``branch`` (``progress(n)`` after
    each) and the secondary bifurcations between them, each located
    (:func:`locate`) unless ``locating`` is False."""
    steps = stabilities([(branch.grid(s), s) for s in branch.steps], k, backend, progress)
    events = sign_changes(steps)
    if locating:
        events = tuple(locate(branch, e, k, backend) for e in events)
    return BranchStability(k, backend, steps, events)
