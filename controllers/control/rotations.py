"""Rotations' log and exp (SO(3) and its rotation vectors), compiled for the ticks."""

from __future__ import annotations

import math

import numpy as np

from ..compiled import MATRIX, VECTOR, kernel

#: Below this sin θ (θ in radians, the same to 1e-15) the rotation's log uses θ / (2 sin θ) ≈ 1/2 +
#: θ²/12, whose next term (7 θ⁴ / 720) is then below 1e-21: the division would lose digits.
SMALL_ANGLE_SIN = 1e-5
#: Beyond this cos θ toward -1 (θ > 2.69 rad) the axis comes from R's symmetric part, not from
#: R - Rᵀ (whose size 2 sin θ vanishes at π and takes the axis's digits with it).
NEAR_PI_COS = -0.9


#: Below this angle, rad, exp₃ uses sin θ / θ ≈ 1 - θ²/6 and 2 sin²(θ/2) / θ² ≈ 1/2 - θ²/24, whose
#: next terms (θ⁴/120, θ⁴/720) are then below 1e-18: the divisions by θ would lose digits.
SMALL_ANGLE = 1e-4


@kernel(MATRIX)
def log3(E):
    """log₃ of a rotation E, Shape (3, 3): the rotation vector θ a, Shape (3,), rad, θ in [0, π].

    θ = atan2(|vee(E - Eᵀ)| / 2, (tr E - 1) / 2), accurate everywhere (acos is not near 0 and π);
    a = vee(E - Eᵀ) / (2 sin θ), or near π the largest column of (E + Eᵀ)/2 - cos θ I = (1 - cos θ)
    a aᵀ, signed by vee (at θ = π exactly both signs are the same rotation: +).
    """
    wx, wy, wz = E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]  # 2 sin θ a
    s = 0.5 * math.sqrt(wx * wx + wy * wy + wz * wz)
    c = min(max(0.5 * (E[0, 0] + E[1, 1] + E[2, 2] - 1.0), -1.0), 1.0)
    theta = math.atan2(s, c)
    out = np.empty(3)
    if c >= NEAR_PI_COS:
        t = 0.5 + theta * theta / 12.0 if s < SMALL_ANGLE_SIN else 0.5 * theta / s
        out[0], out[1], out[2] = t * wx, t * wy, t * wz
        return out
    i = 0
    for k in range(1, 3):
        if E[k, k] > E[i, i]:
            i = k
    one_minus_c = 1.0 - c
    ai = math.sqrt(max((E[i, i] - c) / one_minus_c, 0.0))
    for k in range(3):
        out[k] = ai if k == i else 0.5 * (E[i, k] + E[k, i]) / (one_minus_c * ai)
    if out[0] * wx + out[1] * wy + out[2] * wz < 0.0:
        out *= -1.0
    return theta * out


@kernel(VECTOR)
def exp3(w):
    """exp₃ of a rotation vector w = θ a, Shape (3,), rad: the rotation matrix, Shape (3, 3).

    Rodrigues: cos θ I + (sin θ / θ) [w]x + (2 sin²(θ/2) / θ²) w wᵀ; 1 - cos θ is written as
    2 sin²(θ/2), which keeps its digits at small θ (the difference does not).
    """
    wx, wy, wz = w[0], w[1], w[2]
    t2 = wx * wx + wy * wy + wz * wz
    if t2 < SMALL_ANGLE * SMALL_ANGLE:
        a, b = 1.0 - t2 / 6.0, 0.5 - t2 / 24.0
    else:
        theta = math.sqrt(t2)
        half = math.sin(0.5 * theta)
        a, b = math.sin(theta) / theta, 2.0 * half * half / t2
    c = 1.0 - b * t2
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = c + b * wx * wx, b * wx * wy - a * wz, b * wx * wz + a * wy
    R[1, 0], R[1, 1], R[1, 2] = b * wx * wy + a * wz, c + b * wy * wy, b * wy * wz - a * wx
    R[2, 0], R[2, 1], R[2, 2] = b * wx * wz - a * wy, b * wy * wz + a * wx, c + b * wz * wz
    return R
