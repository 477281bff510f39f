"""PD feedback toward a reference, the form every tracking task shares, and a frame's rotation error."""

from __future__ import annotations

import numpy as np

from ...compiled import FLOAT, VECTOR, kernel


@kernel(VECTOR, VECTOR, VECTOR, VECTOR, FLOAT, FLOAT)
def pd_acceleration(acceleration, error, velocity, measured_velocity, kp, kd):
    """a* + Kp e + Kd (v* - v), elementwise (arrays of one shape; Kp s⁻², Kd s⁻¹): the acceleration asked."""
    return acceleration + kp * error + kd * (velocity - measured_velocity)


def rotation_error(R: np.ndarray, R_ref: np.ndarray) -> np.ndarray:
    """R log₃(Rᵀ R*), Shape (3,), rad, world axes: the turn that takes a frame at R (Shape (3, 3)) to R*."""
    import pinocchio as pin

    return R @ pin.log3(R.T @ R_ref)
