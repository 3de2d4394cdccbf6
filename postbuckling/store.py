"""A followed branch on disk (HDF5), rewritten atomically after every step.

Layout: file attributes ``format`` (FORMAT), ``problem``, ``settings``,
``d_range`` (JSON), ``m``, ``d_w_over_h``, ``supercritical``, ``pitchfork``,
``amplitude_coefficient``, ``amplitude_exponent``, ``complete``, ``message``,
``events`` (JSON: kind, d_over_h, epsilon, wavenumber), ``bloch`` (JSON, when the
Bloch stability was computed: postbuckling.secondary.BranchStability); datasets ``steps/<key>``
(one value per step, STEP_KEYS, each step's grid among them),
``steps/R_over_lg`` and ``steps/q`` (one row per step, zero-padded to the
largest grid; a row's length follows from its grid), and
``path/{delta, epsilon, n_in, n_out, n_theta, q}``.  An optional
attribute that is None (no bifurcation in the range) is not written; no NaN
is ever stored.

The branch born at a period doubling (``double --out FILE.h5``,
SECONDARY_FORMAT) has the attributes of postbuckling.switching.
SecondaryBranch (``m``, ``symmetry``, ``rotate``, ``d_over_h``, ``harmonic``,
``pitchfork``, ``supercritical``, ``complete``, ``message``, ``grid``,
``dealias``, ``problem``, ``settings``, ``d_range``, ``events``, ``bloch``),
the dataset ``mode`` (the critical mode at d_s) and ``steps`` and ``path``
as above, on the m/2 sector's grid.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np

from basestates import Problem
from harness import store
from harness.jsonable import unjson_float

from .branch import STORED_KEYS, Branch, PathPoint, Step
from .fvk import Discretisation
from .secondary import BranchStability
from .sector import Event
from .switching import SecondaryBranch
from .settings import Settings

__all__ = ["create", "write", "read", "create_secondary", "write_secondary", "read_secondary",
           "read_states", "FORMAT", "SECONDARY_FORMAT", "SUFFIXES"]

#: 2: "pitchfork"; 3: the error indicators per step; 4: "stable" per step, "events";
#: 5: each step's and path point's grid (q and R padded to the largest);
#: 6: "stable" from the sector pencil, "sector_lowest" and "sector_harmonic" per step
FORMAT = "postbuckling-branch-6"
#: the branch born at a period doubling (``double --out``): the attributes of
#: postbuckling.switching.SecondaryBranch, its critical mode ``mode``, and
#: ``steps`` and ``path`` as a branch's (on the m/2 sector's grid)
SECONDARY_FORMAT = "postbuckling-secondary-1"
SUFFIXES = (".h5", ".hdf5")
_OPTIONAL = ("d_w_over_h", "supercritical", "pitchfork", "amplitude_coefficient",
             "amplitude_exponent")


def _fill(f, branch: Branch) -> None:
    _fill_common(f, FORMAT, branch.problem, branch)
    f.attrs["m"] = branch.m
    for key in _OPTIONAL:
        value = getattr(branch, key)
        if value is not None:
            f.attrs[key] = float(value)


def _fill_common(f, format: str, problem: Problem, b) -> None:
    """What a branch file and a secondary-branch file both hold: the format,
    problem, settings, d_range, complete, message, events, bloch and the
    groups ``steps`` and ``path`` of ``b`` (a Branch or a SecondaryBranch)."""
    f.attrs["format"] = format
    store.set_json(f.attrs, "problem", asdict(problem))
    store.set_json(f.attrs, "settings", b.settings.to_dict())
    store.set_json(f.attrs, "d_range", list(b.d_range))
    f.attrs["complete"] = bool(b.complete)
    f.attrs["message"] = b.message
    store.set_json(f.attrs, "events", [e.to_dict() for e in b.events])
    if b.bloch is not None:
        store.set_json(f.attrs, "bloch", b.bloch.to_dict())
    _fill_states(f, b.steps, b.path)


def _fill_states(f, steps, path) -> None:
    """The groups ``steps`` and ``path`` (module docstring)."""
    g = f.create_group("steps")
    for key in STORED_KEYS:
        g[key] = np.array([getattr(s, key) for s in steps])
    g["R_over_lg"] = _padded([s.R_over_lg for s in steps])
    g["q"] = _padded([s.q for s in steps])
    p = f.create_group("path")
    for key in ("delta", "epsilon", "n_in", "n_out", "n_theta"):
        p[key] = np.array([getattr(x, key) for x in path])
    p["q"] = _padded([x.q for x in path])


def _read_states(f, problem: Problem, m: int, dealias: bool) -> tuple:
    """(steps, path) from the groups that :func:`_fill_states` wrote, each on
    its own grid of ``m`` folds."""
    g = f["steps"]
    steps = []
    for i in range(len(g["d_over_h"])):
        scalars = {k: g[k][i].item() for k in STORED_KEYS}
        disc = Discretisation(problem, m, scalars["n_in"], scalars["n_out"],
                              scalars["n_theta"], dealias)
        steps.append(Step(R_over_lg=g["R_over_lg"][i][:disc.n_theta],
                          theta=disc.basis.points, q=g["q"][i][:disc.size], **scalars))
    p = f["path"]
    path = []
    for i in range(len(p["delta"])):
        grid = {k: int(p[k][i]) for k in ("n_in", "n_out", "n_theta")}
        size = Discretisation(problem, m, **grid).size
        path.append(PathPoint(float(p["delta"][i]), float(p["epsilon"][i]),
                              p["q"][i][:size], **grid))
    return tuple(steps), tuple(path)


def _padded(rows) -> np.ndarray:
    """Rows of different lengths (grids that grew along the branch) as one
    zero-padded array; each row's length follows from its grid."""
    width = max((len(r) for r in rows), default=0)
    out = np.zeros((len(rows), width))
    for i, r in enumerate(rows):
        out[i, :len(r)] = r
    return out


def create(path, branch: Branch) -> None:
    """Write ``branch`` to a new file ``path`` (in place; see :func:`write`)."""
    store.create(path, lambda f: _fill(f, branch))


def write(path, branch: Branch) -> None:
    """Write ``branch`` to ``path`` atomically (the file is whole or absent)."""
    store.write(path, lambda f: _fill(f, branch))


def read(path) -> Branch:
    """The branch stored at ``path`` (ValueError if it is not one)."""
    with store.opened(path, "a postbuckling branch file", FORMAT) as f:
        problem = _problem(f)
        settings = Settings.from_dict(store.get_json(f.attrs, "settings"))
        opt = {}
        for key in _OPTIONAL:
            opt[key] = float(f.attrs[key]) if key in f.attrs else None
        if opt["supercritical"] is not None:
            opt["supercritical"] = bool(opt["supercritical"])
        m = int(f.attrs["m"])
        steps, path = _read_states(f, problem, m, settings.dealias)
        return Branch(problem, m, settings,
                      tuple(store.get_json(f.attrs, "d_range")), opt["d_w_over_h"],
                      opt["supercritical"], opt["pitchfork"], opt["amplitude_coefficient"],
                      opt["amplitude_exponent"], steps, path, bool(f.attrs["complete"]),
                      str(f.attrs["message"]),
                      tuple(Event(**e) for e in store.get_json(f.attrs, "events")),
                      _bloch(f))


def _problem(f) -> Problem:
    problem = store.get_json(f.attrs, "problem")
    return Problem(**{k: unjson_float(v) for k, v in problem.items()})


def _bloch(f):
    return BranchStability.from_dict(store.get_json(f.attrs, "bloch")) \
        if "bloch" in f.attrs else None


def _fill_secondary(f, sb: SecondaryBranch) -> None:
    _fill_common(f, SECONDARY_FORMAT, sb.grid.problem, sb)
    for key in ("m", "symmetry", "harmonic"):
        f.attrs[key] = int(getattr(sb, key))
    for key in ("rotate", "supercritical"):
        f.attrs[key] = bool(getattr(sb, key))
    f.attrs["d_over_h"] = float(sb.d_over_h)
    f.attrs["pitchfork"] = float(sb.pitchfork)
    f.attrs["grid"] = np.array([sb.grid.n_in, sb.grid.n_out, sb.grid.n_theta])
    f.attrs["dealias"] = bool(sb.grid.dealias)
    f["mode"] = sb.mode


def create_secondary(path, sb: SecondaryBranch) -> None:
    """Write the secondary branch ``sb`` to a new file ``path`` (in place)."""
    store.create(path, lambda f: _fill_secondary(f, sb))


def write_secondary(path, sb: SecondaryBranch) -> None:
    """Write the secondary branch ``sb`` to ``path`` atomically."""
    store.write(path, lambda f: _fill_secondary(f, sb))


def read_secondary(path) -> SecondaryBranch:
    """The secondary branch stored at ``path`` (ValueError if it is not one)."""
    with store.opened(path, "a postbuckling secondary-branch file (double --out)",
                      SECONDARY_FORMAT) as f:
        problem = _problem(f)
        settings = Settings.from_dict(store.get_json(f.attrs, "settings"))
        symmetry = int(f.attrs["symmetry"])
        n_in, n_out, n_theta = (int(n) for n in f.attrs["grid"])
        grid = Discretisation(problem, symmetry, n_in, n_out, n_theta, bool(f.attrs["dealias"]))
        steps, path = _read_states(f, problem, symmetry, grid.dealias)
        return SecondaryBranch(int(f.attrs["m"]), symmetry, bool(f.attrs["rotate"]),
                               float(f.attrs["d_over_h"]), int(f.attrs["harmonic"]),
                               float(f.attrs["pitchfork"]), bool(f.attrs["supercritical"]),
                               steps, tuple(Event(**e) for e in
                                            store.get_json(f.attrs, "events")),
                               bool(f.attrs["complete"]), str(f.attrs["message"]), grid,
                               settings, tuple(store.get_json(f.attrs, "d_range")),
                               f["mode"][()], _bloch(f), path)


def read_states(path) -> Branch:
    """The states stored at ``path`` as a Branch, whether written by ``follow
    --out`` (:func:`read`) or by ``double --out`` (:func:`read_secondary`,
    as its m/2-fold :meth:`~postbuckling.switching.SecondaryBranch.as_branch`)."""
    with store.opened(path, "a postbuckling branch file") as f:
        secondary = f.attrs.get("format") == SECONDARY_FORMAT
    return read_secondary(path).as_branch() if secondary else read(path)
