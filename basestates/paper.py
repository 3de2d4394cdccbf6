"""The paper's reference numbers, quoted once (Yoshida & Wada; docs/derivation.md section 5).

Every module, test and notebook that compares with the paper imports them
from here.  Eq. N are the paper's equations, (S N) its supplement's.
"""
from __future__ import annotations

import math

__all__ = ["C_B", "K_B", "C_S", "K_S", "M0", "D_W0_OVER_H", "C", "K", "A_TYPE_BOUNDARY",
           "SLIP_FRONT_PREFACTOR", "SLIP_ONSET_PREFACTOR", "SCHWERIN"]

#: small lift, linear plate: R = c_b l_g (d/h)^(1/4), F = k_b rho g h l_g^2 (d/h)^(1/2) (Eqs. 16-17)
C_B = 2.0 ** 1.5
K_B = 4.0 * math.pi
#: large lift, O(alpha) about Schwerin's clamped membrane at nu = 1/3 (Eqs. 23-24)
C_S = (32.0 / 9.0) ** 0.25
K_S = 5.0 * math.sqrt(2.0) * math.pi / 3.0
#: Schwerin's membrane: F a^2 / (E h d^3) at nu = 1/3 (S6)
SCHWERIN = math.pi / 3.0
#: frictionless wrinkling of a large sheet, finite-element simulations (Eqs. 30-31)
M0 = 7
D_W0_OVER_H = 16.33
#: friction law m = m0 (1 + c tau), d_w/h = (d_w0/h)(1 + c tau)^2 for tau < 2 (Eqs. 34-35)
C = 0.14
#: d_w / h = k m^2 (Eq. 33)
K = 0.33
#: Type I / II boundary a / l_g below which global buckling comes first (Eq. 38)
A_TYPE_BOUNDARY = 16.3
#: partial slip: the prefactors the paper fits to its simulations for the slip
#: front r* (S38) and the onset of complete slip d* (S39)
SLIP_FRONT_PREFACTOR = 1.07
SLIP_ONSET_PREFACTOR = 0.23
