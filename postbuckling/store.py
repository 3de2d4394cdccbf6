"""A followed branch on disk (HDF5), rewritten atomically after every step.

Layout: file attributes ``format`` (FORMAT), ``problem``, ``settings``,
``d_range`` (JSON), ``m``, ``d_w_over_h``, ``supercritical``, ``pitchfork``,
``amplitude_coefficient``, ``amplitude_exponent``, ``complete``, ``message``,
``events`` (JSON: kind, d_over_h, epsilon, wavenumber); datasets ``steps/<key>``
(one value per step, STEP_KEYS), ``steps/R_over_lg`` and ``steps/q`` (one
row per step), ``theta`` and ``path/{delta, epsilon, q}``.  An optional
attribute that is None (no bifurcation in the range) is not written; no NaN
is ever stored.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np

from basestates import Problem
from harness import store
from harness.jsonable import unjson_float

from .branch import STORED_KEYS, Branch, PathPoint, Step
from .sector import Event
from .settings import Settings

__all__ = ["create", "write", "read", "FORMAT", "SUFFIXES"]

#: 2: "pitchfork"; 3: the error indicators per step; 4: "stable" per step, "events"
FORMAT = "postbuckling-branch-4"
SUFFIXES = (".h5", ".hdf5")
_OPTIONAL = ("d_w_over_h", "supercritical", "pitchfork", "amplitude_coefficient",
             "amplitude_exponent")


def _fill(f, branch: Branch) -> None:
    f.attrs["format"] = FORMAT
    store.set_json(f.attrs, "problem", asdict(branch.problem))
    store.set_json(f.attrs, "settings", branch.settings.to_dict())
    store.set_json(f.attrs, "d_range", list(branch.d_range))
    f.attrs["m"] = branch.m
    for key in _OPTIONAL:
        value = getattr(branch, key)
        if value is not None:
            f.attrs[key] = float(value)
    f.attrs["complete"] = branch.complete
    f.attrs["message"] = branch.message
    store.set_json(f.attrs, "events", [e.to_dict() for e in branch.events])
    g = f.create_group("steps")
    for key in STORED_KEYS:
        g[key] = np.array([getattr(s, key) for s in branch.steps])
    n_theta = branch.settings.n_theta
    size = len(branch.steps[0].q) if branch.steps else 0
    g["R_over_lg"] = np.array([s.R_over_lg for s in branch.steps]).reshape(-1, n_theta)
    g["q"] = np.array([s.q for s in branch.steps]).reshape(len(branch.steps), size)
    f["theta"] = branch.steps[0].theta if branch.steps else np.zeros(0)
    p = f.create_group("path")
    p["delta"] = np.array([x.delta for x in branch.path])
    p["epsilon"] = np.array([x.epsilon for x in branch.path])
    size = len(branch.path[0].q) if branch.path else 0
    p["q"] = np.array([x.q for x in branch.path]).reshape(len(branch.path), size)


def create(path, branch: Branch) -> None:
    """Write ``branch`` to a new file ``path`` (in place; see :func:`write`)."""
    store.create(path, lambda f: _fill(f, branch))


def write(path, branch: Branch) -> None:
    """Write ``branch`` to ``path`` atomically (the file is whole or absent)."""
    store.write(path, lambda f: _fill(f, branch))


def read(path) -> Branch:
    """The branch stored at ``path`` (ValueError if it is not one)."""
    with store.opened(path, "a postbuckling branch file", FORMAT) as f:
        problem = store.get_json(f.attrs, "problem")
        problem = Problem(**{k: unjson_float(v) for k, v in problem.items()})
        settings = Settings.from_dict(store.get_json(f.attrs, "settings"))
        opt = {}
        for key in _OPTIONAL:
            opt[key] = float(f.attrs[key]) if key in f.attrs else None
        if opt["supercritical"] is not None:
            opt["supercritical"] = bool(opt["supercritical"])
        g = f["steps"]
        theta = f["theta"][()]
        steps = []
        for i in range(len(g["d_over_h"])):
            steps.append(Step(R_over_lg=g["R_over_lg"][i], theta=theta, q=g["q"][i],
                              **{k: g[k][i].item() for k in STORED_KEYS}))
        p = f["path"]
        path = tuple(PathPoint(float(d), float(e), q) for d, e, q in
                     zip(p["delta"][()], p["epsilon"][()], p["q"][()]))
        return Branch(problem, int(f.attrs["m"]), settings,
                      tuple(store.get_json(f.attrs, "d_range")), opt["d_w_over_h"],
                      opt["supercritical"], opt["pitchfork"], opt["amplitude_coefficient"],
                      opt["amplitude_exponent"], tuple(steps), path, bool(f.attrs["complete"]),
                      str(f.attrs["message"]),
                      tuple(Event(**e) for e in store.get_json(f.attrs, "events")))

