"""Linear stability (wrinkling) of the lifted heavy sheet.

Problem / solver kept apart: :mod:`stability.operator` builds the m-mode
pencil, :mod:`stability.eigen` solves it (dense QZ, ARPACK or SLEPc),
:mod:`stability.threshold` finds d_w(m), m* and d_w.
"""
from .profile import Profile
from .operator import DEFAULT_MODEL, MODELS, Pencil, assemble
from .eigen import BACKENDS, SlepcMissing, slepc_available
from .spectrum import Eigenpair, smallest
from .threshold import DEFAULT_MODES, ModeThreshold, ThresholdResult, lambda_min, threshold
from .load import load_multiplier
from . import fit, plot, scan  # modules: stability.scan.scan, stability.fit.fit, stability.plot



__all__ = ["Profile", "MODELS", "BACKENDS", "DEFAULT_MODEL", "Pencil", "assemble",
           "SlepcMissing", "slepc_available", "Eigenpair", "smallest", "ModeThreshold",
           "ThresholdResult", "lambda_min", "threshold", "load_multiplier", "DEFAULT_MODES",
           "fit", "plot", "scan"]
