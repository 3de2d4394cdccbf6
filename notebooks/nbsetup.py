"""Shared setup of the notebooks in this folder: ``import nbsetup`` comes first.

Importing this module

* limits BLAS to one thread (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``,
  ``MKL_NUM_THREADS``, each only if not already set).  The dense problems of
  the toolkit are small, and on a loaded 2-core machine a multi-threaded
  OpenBLAS is up to 100x slower than a single thread.  The variables are read
  when numpy loads its BLAS, so this module must be imported before numpy;
* defines :data:`FULL`: the notebooks run at a reduced resolution for CI
  (each well under a minute) unless ``SHEET_FULL_RESOLUTION=1`` is set in the
  environment of the kernel, for publication runs;
* starts the clock: :data:`T0` and :func:`elapsed`.

The toolkit itself is imported as an installed package (``pip install -e .``
at the repository root); nothing here touches ``sys.path``.  The notebooks
run with this folder as the working directory, which is how the kernel finds
this module.
"""
import os
import time

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
del _var

__all__ = ["FULL", "T0", "elapsed"]

#: True for a publication run (``SHEET_FULL_RESOLUTION=1``), False for the reduced CI run.
FULL = os.environ.get("SHEET_FULL_RESOLUTION") == "1"

#: time.time() when the notebook started (when this module was first imported).
T0 = time.time()


def elapsed() -> float:
    """Seconds since :data:`T0`."""
    return time.time() - T0
