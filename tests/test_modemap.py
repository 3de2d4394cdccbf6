"""The stability map lambda_min(d, m) and its neutral curve (stability.modemap)."""
import math

import numpy as np

from basestates import Problem
from stability.modemap import mode_curve, neutral_curve


def test_neutral_curve_interpolates_the_root(synthetic_map):
    deltas, modes, lam = synthetic_map
    dw = neutral_curve(deltas, lam)
    np.testing.assert_allclose(dw, 17.0 + (modes - 7.0) ** 2 / 4.0, rtol=0, atol=1e-12)
    # a mode stable on the whole grid gives NaN
    lam2 = lam.copy()
    lam2[:, 0] = 1.0
    assert math.isnan(neutral_curve(deltas, lam2)[0])



def test_mode_curve_brackets_the_threshold():
    """The map's sign change of mode 7 lies in the grid cell that holds d_w(7) ~ 16.84."""
    deltas, states, lam = mode_curve(Problem(nu=0.47, x0=0.3), [15.0, 16.0, 17.0, 18.0],
                                     modes=(7,), N=32, N_base=64)
    assert lam.shape == (4, 1) and len(states) == 4
    assert lam[1, 0] > 0 > lam[2, 0]
    assert 16.0 < neutral_curve(deltas, lam)[0] < 17.0
