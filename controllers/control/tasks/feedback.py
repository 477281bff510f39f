"""PD feedback toward a reference, the form every tracking task shares, and a frame's rotation error."""

from __future__ import annotations

import math

import numpy as np

from ...compiled import ANY_MATRIX, ANY_VECTOR, FLOAT, MATRIX, VECTOR, kernel

#: Below this sin θ (θ in radians, the same to 1e-15) the rotation's log uses θ / (2 sin θ) ≈ 1/2 +
#: θ²/12, whose next term (7 θ⁴ / 720) is then below 1e-21: the division would lose digits.
SMALL_ANGLE_SIN = 1e-5
#: Beyond this cos θ toward -1 (θ > 2.69 rad) the axis comes from R's symmetric part, not from
#: R - Rᵀ (whose size 2 sin θ vanishes at π and takes the axis's digits with it).
NEAR_PI_COS = -0.9


@kernel(VECTOR, VECTOR, VECTOR, VECTOR, FLOAT, FLOAT)
def pd_acceleration(acceleration, error, velocity, measured_velocity, kp, kd):
    """a* + Kp e + Kd (v* - v), elementwise (arrays of one shape; Kp s⁻², Kd s⁻¹): the acceleration asked."""
    return acceleration + kp * error + kd * (velocity - measured_velocity)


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


@kernel(ANY_MATRIX, ANY_MATRIX)
def rotation_error(R, R_ref):
    """R log₃(Rᵀ R*), Shape (3,), rad, world axes: the turn that takes a frame at R (Shape (3, 3)) to R*.

    The 3 x 3 products are written out: R is a view of a placement (any strides), where `@` would
    take numba's slower general path.
    """
    E = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            E[i, j] = R[0, i] * R_ref[0, j] + R[1, i] * R_ref[1, j] + R[2, i] * R_ref[2, j]
    w = log3(E)
    out = np.empty(3)
    for i in range(3):
        out[i] = R[i, 0] * w[0] + R[i, 1] * w[1] + R[i, 2] * w[2]
    return out


@kernel(ANY_MATRIX, ANY_VECTOR, ANY_MATRIX, VECTOR, VECTOR, VECTOR, MATRIX, VECTOR, VECTOR, FLOAT, FLOAT)
def frame_feedback(R, p, R_ref, p_ref, velocity, acceleration, J, v, drift, kp, kd):
    """What J q̈ is asked to be for a frame to follow its reference, Shape (6,), [linear; angular], world axes.

    a* + Kp [p* - p; R log₃(Rᵀ R*)] + Kd (v* - J v) - J̇ v: `pd_acceleration` on the frame's pose
    error less its drift (R Shape (3, 3), p (3,) measured; R*, p*, v* (6,), a* (6,) the reference;
    J Shape (6, nv) and drift (6,) as `DynamicsTerms` has them; v Shape (nv,)).
    """
    error = np.empty(6)
    error[:3] = p_ref - p
    error[3:] = rotation_error(R, R_ref)
    return pd_acceleration(acceleration, error, velocity, J @ v, kp, kd) - drift
