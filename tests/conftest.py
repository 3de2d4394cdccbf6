import os
import sys

import pytest
from hypothesis import settings

# property tests: no wall-clock deadline (a loaded machine is not a failure) and
# no example database written into the checkout
settings.register_profile("toolkit", deadline=None, database=None)
settings.load_profile("toolkit")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)


@pytest.fixture(autouse=True, scope="session")
def _one_blas_thread():
    """Small matrices: one BLAS thread is faster and keeps results bit-reproducible."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1, user_api="blas"):
        yield


@pytest.fixture
def slepc():
    """Skip without SLEPc, unless SHEET_REQUIRE_SLEPC=1 (CI), where it fails."""
    from stability.eigen import SLEPC_HINT, slepc_available
    if not slepc_available():
        if os.environ.get("SHEET_REQUIRE_SLEPC") == "1":
            pytest.fail("SHEET_REQUIRE_SLEPC=1 but slepc4py is not importable: " + SLEPC_HINT)
        pytest.skip("slepc4py not installed: " + SLEPC_HINT)
    return True


@pytest.fixture
def synthetic_map():
    """A stability map lambda(d, m) = (m - 7)^2 / 4 + 17 - d, whose neutral curve
    is d = 17 + (m - 7)^2 / 4: (deltas, modes, lam)."""
    import numpy as np
    deltas = np.linspace(10.0, 24.0, 15)
    modes = np.arange(4, 12)
    lam = (modes[None, :] - 7.0) ** 2 / 4.0 + 17.0 - deltas[:, None]
    return deltas, modes, lam
