"""The Pinocchio quantities one control tick needs, computed once per tick for (q, v).

All in the world frame. Frame Jacobians are Pinocchio's LOCAL_WORLD_ALIGNED ones: rows 0-2 the
linear velocity of the frame's origin, rows 3-5 its angular velocity, both along world axes. A
frame's drift is its classical acceleration at q̈ = 0 (J̇ q̇ with the ω × v term), so the frame's
linear and angular acceleration are J q̈ + drift.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class DynamicsTerms:
    """Everything a tick reads from Pinocchio.

    Attributes:
        q, v: Shape (nq,), (nv,): the state they were computed at.
        com: Shape (3,): CoM, metres. com_velocity: Shape (3,), m/s.
        momentum: Shape (6,): centroidal momentum [m ċ; L], L about the CoM.
        centroidal_map: A_g, Shape (6, nv): momentum = A_g v.
        centroidal_drift: Ȧ_g v, Shape (6,): the momentum rate at q̈ = 0 (A_g q̈ + Ȧ_g v = ḣ).
        jacobians: Frame name -> Shape (6, nv).
        drifts: Frame name -> Shape (6,).
        placements: Frame name -> (rotation (3, 3), position (3,)).
        base_rotation: Shape (3, 3): the free-flyer's orientation.
        base_angular_velocity: Shape (3,), rad/s, in the base frame (v[3:6]).
        world_jacobians: Frame name -> Shape (6, nv), in Pinocchio's WORLD convention (the velocity
            of the body's point at the world origin, and ω): its transpose takes a wrench about
            the world origin to generalized forces.
    """

    q: np.ndarray
    v: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    momentum: np.ndarray
    centroidal_map: np.ndarray
    centroidal_drift: np.ndarray
    jacobians: dict
    drifts: dict
    placements: dict
    base_rotation: np.ndarray
    base_angular_velocity: np.ndarray
    world_jacobians: dict | None = None


def dynamics_terms(robot, q: np.ndarray, v: np.ndarray, frames) -> DynamicsTerms:
    """Compute the terms at (q, v) for the named frames (surfaces or model frames).

    Args:
        robot: The `mcwcm.robots.Robot`.
        q: Shape (nq,), unchecked (the control loop's own state).
        v: Shape (nv,).
        frames: Names of the frames whose Jacobian, drift and placement are wanted.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    # one kinematic pass with q̈ = 0 leaves each body's drift acceleration in data.a; the centroidal
    # pass after it recomputes the placements and fills the joint Jacobians without touching data.a
    pin.forwardKinematics(model, data, q, v, _zero_acceleration(model.nv))
    pin.computeCentroidalMapTimeVariation(model, data, q, v)  # A_g, its derivative, h_g, the CoM, data.J
    A_g = np.ascontiguousarray(data.Ag)  # a copy (Pinocchio's is column-major), in the kernels' layout
    momentum = A_g @ v
    drift_g = np.array(data.dAg) @ v
    com = np.array(data.com[0])
    world, origin = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED, pin.ReferenceFrame.WORLD
    jacobians, drifts, placements, world_jacobians = {}, {}, {}, {}
    for name in frames:
        fid = robot.frame_id(name)
        M = pin.updateFramePlacement(model, data, fid).homogeneous  # a fresh array: its views are this tick's own
        jacobians[name] = pin.getFrameJacobian(model, data, fid, world)
        drifts[name] = pin.getFrameClassicalAcceleration(model, data, fid, world).vector
        placements[name] = (M[:3, :3], M[:3, 3])
        world_jacobians[name] = pin.getFrameJacobian(model, data, fid, origin)
    return DynamicsTerms(q, v, com, momentum[:3] / robot.mass, momentum, A_g, drift_g, jacobians, drifts, placements,
                         data.oMi[1].rotation.copy(), np.array(v[3:6]), world_jacobians)


@functools.cache
def _zero_acceleration(nv: int) -> np.ndarray:
    """q̈ = 0 for the drift pass, made once per size (read-only: Pinocchio only reads it)."""
    a = np.zeros(nv)
    a.flags.writeable = False
    return a
