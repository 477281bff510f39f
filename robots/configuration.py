"""Pinocchio's free-flyer layout: where the floating base and the joints sit in q, v and their matrices.

A floating-base robot's configuration q, Shape (nq,), starts with the base's `BASE_NQ` = 7
coordinates: its position (3, world frame, m), then its orientation as a unit quaternion
x y z w (4). The nq - 7 joint coordinates follow, in the model's joint order.

A tangent vector, Shape (nv,), starts with the base's `BASE_NV` = 6 coordinates: linear then
angular velocity, both in the base frame. The nv - 6 joints follow. That covers v, q̈, a step dq,
and the generalized forces τ and h. The rows of the mass matrix M, Shape (nv, nv), and of a
Jacobian's transpose Jᵀ, Shape (nv, k), are laid out the same way, as are the columns of a
Jacobian J, Shape (k, nv). Pinocchio gives the joint limits for every coordinate, the base's
included: position limits over q's layout, velocity and effort limits over v's.

Each function here returns numpy's basic slice of its argument, so a view. Writing into it writes
into the array given, and its numbers are those of the slice it names, bit for bit. The joint
position limits, for instance, are the model's own `lowerPositionLimit[7:]`. Nothing outside this
module slices the base off by hand (tests/test_configuration.py checks the sources).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Entries of q that are the base: position (3), then quaternion x y z w (4).
BASE_NQ = 7
#: Entries of v (and of every tangent vector) that are the base: linear (3), then angular (3) velocity.
BASE_NV = 6

_JOINTS_OF_Q = slice(BASE_NQ, None)
#: Pinocchio's index of the first joint after the free flyer (0 is the universe, 1 the free flyer).
FIRST_JOINT = 2
_BASE_OF_V = slice(None, BASE_NV)
_JOINTS_OF_V = slice(BASE_NV, None)


def joint_positions(q: np.ndarray) -> np.ndarray:
    """The joint coordinates of q: Shape (nq,) -> Shape (nq - 7,), a view (q[7:])."""
    return q[_JOINTS_OF_Q]


def set_joint_positions(q: np.ndarray, joints) -> None:
    """Write `joints` (Shape (nq - 7,), or what broadcasts to it) into q's joint coordinates, in place."""
    q[_JOINTS_OF_Q] = joints


def base_rows(x: np.ndarray) -> np.ndarray:
    """The base's rows of a tangent-space array: Shape (nv, ...) -> Shape (6, ...), a view (x[:6]).

    For v, q̈, τ, h (the base's rows of τ are the unactuated ones), and the rows of M or Jᵀ.
    """
    return x[_BASE_OF_V]


def joint_rows(x: np.ndarray) -> np.ndarray:
    """The joints' rows of a tangent-space array: Shape (nv, ...) -> Shape (nv - 6, ...), a view (x[6:]).

    For v, q̈, τ, h, and the rows of M or Jᵀ (the actuated rows of the dynamics).
    """
    return x[_JOINTS_OF_V]


def base_columns(J: np.ndarray) -> np.ndarray:
    """The base's columns of a Jacobian: Shape (k, nv) -> Shape (k, 6), a view (J[:, :6])."""
    return J[:, _BASE_OF_V]


def joint_columns(J: np.ndarray) -> np.ndarray:
    """The joints' columns of a Jacobian: Shape (k, nv) -> Shape (k, nv - 6), a view (J[:, 6:])."""
    return J[:, _JOINTS_OF_V]


def joint_slice(nv: int) -> slice:
    """The joints' indices of a tangent vector of size nv, as the slice ``slice(6, nv)``."""
    return slice(BASE_NV, nv)


def joint_position_limits(model) -> tuple[np.ndarray, np.ndarray]:
    """The joints' (lower, upper) position limits of a Pinocchio model, Shape (nq - 7,) each, rad (or m).

    Slices of the model's `lowerPositionLimit` and `upperPositionLimit` (the base's 7 dropped).
    """
    return model.lowerPositionLimit[_JOINTS_OF_Q], model.upperPositionLimit[_JOINTS_OF_Q]


def joint_names(model) -> list[str]:
    """The actuated joints' names, in the order of `joint_positions` (every joint after the free flyer has one coordinate)."""
    return [str(model.names[j]) for j in range(FIRST_JOINT, model.njoints)]


def joint_velocity_limits(model) -> np.ndarray:
    """The joints' velocity limits of a Pinocchio model, Shape (nv - 6,), rad/s (or m/s): `velocityLimit[6:]`."""
    return model.velocityLimit[_JOINTS_OF_V]


def joint_effort_limits(model) -> np.ndarray:
    """The joints' effort limits of a Pinocchio model, Shape (nv - 6,), N m (or N): `effortLimit[6:]`."""
    return model.effortLimit[_JOINTS_OF_V]


@dataclass(frozen=True, eq=False)
class JointBounds:
    """A model's joint limits, copied once and read-only (the base's entries dropped).

    Attributes:
        lower, upper: Shape (nq - 7,): position limits, rad (or m).
        velocity: Shape (nv - 6,): velocity limits, rad/s (or m/s).
        effort: Shape (nv - 6,): effort limits, N m (or N).
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray

    @classmethod
    def of(cls, model) -> JointBounds:
        """The bounds of a Pinocchio model (anything with its four limit vectors)."""
        lower, upper = joint_position_limits(model)
        arrays = [np.array(a, dtype=float) for a in (lower, upper, joint_velocity_limits(model), joint_effort_limits(model))]
        for a in arrays:
            a.flags.writeable = False
        return cls(*arrays)
