"""Bloch stability along a followed branch, and the secondary bifurcations it shows.

For every reported step of a :class:`~postbuckling.branch.Branch` the
verdicts of :mod:`postbuckling.spectra` (each block's lowest eigenvalue,
its harmonic, the rotation's eigenvalue); between two consecutive wrinkled
steps, a block whose lowest eigenvalue changes sign is a secondary
bifurcation into the harmonics of that block: it is reported with the
bracket of reported lifts, the lift where the linear interpolant of the
eigenvalue vanishes (an estimate between the steps, not a located root:
refine ``--d-range`` around it), the block j, the harmonic of the critical
mode (at the step where the eigenvalue is negative), whether stability is
lost or regained, and whether every block is positive after it.  Crossings
on the axisymmetric part of the branch are the primary thresholds d_w(m')
of the linear toolkit, not secondary bifurcations, and are not listed
(docs/postbuckling.md section 7).
"""
from __future__ import annotations

from dataclasses import dataclass

from .branch import Branch
from .spectra import BlockVerdict, verdicts

__all__ = ["StepStability", "Secondary", "BranchStability", "along", "SECONDARY_KINDS"]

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
                                      b["imaginary"], b["rotation"]) for b in d["blocks"]))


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

    def __post_init__(self):
        if self.kind not in SECONDARY_KINDS:
            raise ValueError(f"Secondary.kind = {self.kind!r}: one of {SECONDARY_KINDS}")

    def describe(self, m: int) -> str:
        lo, hi = self.bracket
        what = "loses stability" if self.kind == "loses" else "regains stability"
        return (f"the {m}-fold branch {what} in Bloch block j = {self.bloch} (harmonic "
                f"{self.harmonic}) between d/h = {lo:g} and {hi:g} (~{self.d_over_h:.4g} by "
                f"interpolation){'; the first loss' if self.first else ''}; "
                f"{'stable' if self.stable_after else 'unstable'} after it")

    def to_dict(self) -> dict:
        return {"d_over_h": self.d_over_h, "bracket": list(self.bracket), "bloch": self.bloch,
                "harmonic": self.harmonic, "kind": self.kind,
                "stable_after": self.stable_after, "first": self.first}

    @classmethod
    def from_dict(cls, d: dict) -> "Secondary":
        return cls(float(d["d_over_h"]), tuple(d["bracket"]), int(d["bloch"]),
                   int(d["harmonic"]), d["kind"], bool(d["stable_after"]), bool(d["first"]))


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


def _secondaries(steps) -> tuple:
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


def along(branch: Branch, k: int = 6, backend: str = "scipy", progress=None) -> BranchStability:
    """The Bloch verdicts of every step of ``branch`` (``progress(n)`` after
    each) and the secondary bifurcations between them."""
    tick = progress or (lambda n: None)
    steps = []
    for i, s in enumerate(branch.steps):
        v = verdicts(branch.grid(s), s.q, s.d_over_h, k, backend)
        steps.append(StepStability(s.d_over_h, s.wrinkled, v))
        tick(i + 1)
    return BranchStability(k, backend, tuple(steps), _secondaries(steps))
