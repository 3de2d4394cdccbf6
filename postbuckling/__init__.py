"""Past the threshold: the lifted sheet as a nonlinear 2-D FvK plate with
unilateral contact (stage 1: frictionless, m-fold symmetric states).

Modules, one idea each (docs/postbuckling.md): ``angular`` (the sector's
cosine collocation), ``mapped`` (a Chebyshev patch between two curves),
``fvk`` (the discrete equations with the detachment line R(theta) as
unknown), ``newton`` (the corrector), ``axisymmetric`` (the base branch from
the plate), ``bifurcation`` (the zero of the harmonic-m Jacobian),
``contact`` (the complementarity checks), ``observables`` (force, amplitude,
energy, sampling), ``continuation`` (:func:`follow`), ``branch`` (results),
``settings``, ``store`` (HDF5), ``cli`` (``python -m postbuckling``),
``validate`` (the README table), ``plot`` (figures).
"""
from .branch import Branch, PathPoint, Step
from .continuation import follow
from .fvk import Discretisation
from .newton import NewtonError
from .settings import DEFAULTS, Settings

__all__ = ["follow", "Branch", "Step", "PathPoint", "Settings", "DEFAULTS",
           "Discretisation", "NewtonError"]
