"""PD feedback toward a reference, the form every tracking task shares, and a frame's rotation error (`rotations.log3`)."""

from __future__ import annotations

import numpy as np

from ...compiled import ANY_MATRIX, ANY_VECTOR, FLOAT, MATRIX, VECTOR, kernel
from ..rotations import log3


@kernel(VECTOR, VECTOR, VECTOR, VECTOR, FLOAT, FLOAT)
def pd_acceleration(acceleration, error, velocity, measured_velocity, kp, kd):
    """a* + Kp e + Kd (v* - v), elementwise (arrays of one shape; Kp s⁻², Kd s⁻¹): the acceleration asked."""
    return acceleration + kp * error + kd * (velocity - measured_velocity)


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
