"""BLAS threading for the small dense solves of this package.

The matrices here are at most a few hundred wide.  A multi-threaded BLAS
spends more on synchronisation than it gains on them (measured: a threshold
2x slower with 2 threads on an idle 2-core machine, up to 20x on a loaded
one), so the solvers run with one BLAS thread by default and parallelism is
over parameter points (MPI ranks).  ``SHEET_BLAS_THREADS`` sets another count;
``SHEET_BLAS_THREADS=0`` leaves the BLAS alone.
"""
from __future__ import annotations

import contextlib
import functools
import os

from threadpoolctl import threadpool_limits

__all__ = ["blas_threads", "single_threaded"]


def blas_threads():
    """Context manager limiting BLAS to SHEET_BLAS_THREADS threads (default 1)."""
    n = int(os.environ.get("SHEET_BLAS_THREADS", "1"))
    if n <= 0:
        return contextlib.nullcontext()
    return threadpool_limits(limits=n, user_api="blas")


def single_threaded(fn):
    """Run ``fn`` inside :func:`blas_threads` (restored on return)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with blas_threads():
            return fn(*args, **kwargs)
    return wrapper
