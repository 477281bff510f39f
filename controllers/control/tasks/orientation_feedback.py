"""PD feedback toward a frame's orientation, shared by the base and swing tasks."""

from __future__ import annotations

import numpy as np

from ..motion_reference import FrameReference
from .feedback import pd_acceleration, rotation_error


def orientation_feedback(fr: FrameReference, R: np.ndarray, omega: np.ndarray, gains: tuple[float, float]) -> np.ndarray:
    """The angular acceleration asked of a frame, world axes, rad s⁻², Shape (3,).

    ω̇* + Kp R log₃(Rᵀ R*) + Kd (ω* - ω): the reference's angular acceleration plus PD feedback on
    the rotation error (axis-angle, world axes) and the angular velocity.

    Args:
        fr: The frame's reference (rotation R*, velocity [v*; ω*], acceleration [a*; ω̇*]).
        R: Shape (3, 3): its measured orientation.
        omega: Shape (3,): its angular velocity, world axes, rad/s.
        gains: (Kp s⁻², Kd s⁻¹).
    """
    kp, kd = gains
    return pd_acceleration(fr.acceleration[3:], rotation_error(R, fr.rotation), fr.velocity[3:], omega, kp, kd)
