"""Linear stability (wrinkling) of the lifted heavy sheet.

Problem / solver kept apart.  The flat numerical core: :mod:`stability.settings`
(the one Settings object: defaults and validation), :mod:`stability.profile`
(the base-state field protocol and user-supplied profiles),
:mod:`stability.operator` (the m-mode pencil), :mod:`stability.eigen` (dense
QZ, ARPACK, SLEPc), :mod:`stability.spectrum` (lambda_min with spurious-mode
rejection), :mod:`stability.threshold` (d_w(m), m*, d_w),
:mod:`stability.modemap` (lambda_min on a (d, m) grid), :mod:`stability.load`
(the load multiplier), :mod:`stability.fit` (the friction law).
Orchestration: :mod:`stability.scans` (grids, drivers, tables) and
:mod:`stability.validate` (the README table).  Presentation:
:mod:`stability.plot` (figures) and :mod:`stability.cli` (``python -m stability``).
"""
from .settings import BACKENDS, DEFAULTS, MODELS, Settings
from .profile import BaseFields, Profile
from .operator import Pencil, assemble
from .eigen import SlepcMissing, slepc_available
from .spectrum import Eigenpair, smallest
from .threshold import ModeThreshold, ThresholdResult, find_threshold, lambda_min
from .load import load_multiplier
from . import threshold

__all__ = ["Settings", "DEFAULTS", "MODELS", "BACKENDS", "Profile", "BaseFields", "Pencil",
           "assemble", "SlepcMissing", "slepc_available", "Eigenpair", "smallest",
           "ModeThreshold", "ThresholdResult", "find_threshold", "lambda_min",
           "load_multiplier", "fit", "modemap", "plot", "scans", "threshold"]

#: submodules imported on first use (``st.plot``, ``st.scans``): ``import
#: stability`` stays cheap and never imports matplotlib or the scan drivers
_ON_DEMAND = ("fit", "modemap", "plot", "scans")


def __getattr__(name):
    if name in _ON_DEMAND:
        import importlib
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
