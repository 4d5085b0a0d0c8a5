"""The kernel's shared vocabulary: outcome codes, the parameter vector's layout and the
body-to-earth rotation (state layout: :mod:`.kernel`)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

# Outcome codes of :func:`~shipstab_cli.dynamics.kernel.simulate`.
SURVIVE, CAPSIZE_ROLL, CAPSIZE_MEAN_HEEL, DIVERGED, SINK = 0, 1, 2, 3, 4

# Indices into the parameter vector ``par`` of :func:`~shipstab_cli.dynamics.kernel.simulate`.
(P_RHO, P_G, P_MASS, P_DT, P_DURATION, P_RAMP, P_COSB, P_SINB, P_DS, P_NS, P_CAP_ROLL,
 P_CAP_HEEL, P_CAP_WINDOW, P_B44_LIN, P_B44_QUAD, P_K_SURGE, P_K_SWAY, P_K_YAW, P_C_SURGE,
 P_C_SWAY, P_C_YAW, P_REC_EVERY, P_DEPTH, P_CAPTIVE, P_ZLIM) = range(25)
N_PAR = 25


@nb.njit(cache=True, error_model="numpy")
def rotation_matrix(phi: float, theta: float, psi: float, out: np.ndarray) -> None:
    """R = R_z(ψ) R_y(θ) R_x(φ), body → earth, into ``out`` (3, 3)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    out[0, 0] = cp * ct
    out[0, 1] = cp * st * sf - sp * cf
    out[0, 2] = cp * st * cf + sp * sf
    out[1, 0] = sp * ct
    out[1, 1] = sp * st * sf + cp * cf
    out[1, 2] = sp * st * cf - cp * sf
    out[2, 0] = -st
    out[2, 1] = ct * sf
    out[2, 2] = ct * cf
