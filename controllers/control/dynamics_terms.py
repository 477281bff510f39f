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

from ..compiled import ANY_MATRIX, ANY_VECTOR, kernel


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
        frames: The frames of `jacobians`, in the order they were asked for (None: unknown).
        stacked_jacobians: Shape (6 n, nv): their Jacobians stacked in that order (each of
            `jacobians` is a view of its block), or None.
        stacked_drifts: Shape (6 n,): their drifts, likewise (`drifts` views it), or None.
        stacked_placements: Shape (n, 4, 4): their homogeneous placements (`placements` views
            it), or None.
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
    frames: tuple | None = None
    stacked_jacobians: np.ndarray | None = None
    stacked_drifts: np.ndarray | None = None
    stacked_placements: np.ndarray | None = None

    def rows_of(self, names) -> tuple[np.ndarray, np.ndarray]:
        """(J, drift) of these frames stacked, Shapes (6 n, nv) and (6 n,).

        Views of this tick's stacks when the names are its first frames (a tick's contacts are:
        `controller.phase_terms` asks for them first), copies otherwise.
        """
        names = tuple(names)
        n = len(names)
        if self._leading(names):
            return self.stacked_jacobians[:6 * n], self.stacked_drifts[:6 * n]
        if not n:
            return np.zeros((0, self.v.shape[0])), np.zeros(0)
        return np.concatenate([self.jacobians[s] for s in names]), np.concatenate([self.drifts[s] for s in names])

    def origins_of(self, names) -> np.ndarray:
        """These frames' origins, Shape (n, 3), world frame, m: a view when they are this tick's first frames."""
        names = tuple(names)
        if self._leading(names):
            return self.stacked_placements[:len(names), :3, 3]
        return np.array([self.placements[s][1] for s in names], dtype=float).reshape(len(names), 3)

    def _leading(self, names: tuple) -> bool:
        """Whether `names` are this tick's first frames, in order (their stacked rows are then views)."""
        return self.frames is not None and self.frames[:len(names)] == names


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
    # one kinematic pass with q̈ = 0 leaves each body's drift acceleration in data.a, from which the
    # centroidal momentum's rate at q̈ = 0 (Ȧ_g v) follows with no pass of its own; the centroidal
    # map's pass after it recomputes the placements and fills the joint Jacobians without touching
    # data.a (computeCentroidalMapTimeVariation would redo the velocities to give Ȧ_g itself)
    pin.forwardKinematics(model, data, q, v, _zero_acceleration(model.nv))
    drift_g = pin.computeCentroidalMomentumTimeVariation(model, data).vector  # [linear; angular], a fresh array
    pin.computeCentroidalMap(model, data, q)  # A_g, the CoM, data.J
    A_g, momentum, com = _centroidal(data.Ag, data.com[0], v)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    frames = tuple(frames)
    J, drift, placed = np.empty((6 * len(frames), model.nv)), np.empty(6 * len(frames)), np.empty((len(frames), 4, 4))
    jacobians, drifts, placements = {}, {}, {}
    for i, name in enumerate(frames):
        fid = robot.frame_id(name)
        M = placed[i]
        M[:] = pin.updateFramePlacement(model, data, fid).homogeneous
        rows = slice(6 * i, 6 * i + 6)
        J[rows] = pin.getFrameJacobian(model, data, fid, world)
        drift[rows] = pin.getFrameClassicalAcceleration(model, data, fid, world).vector
        jacobians[name], drifts[name], placements[name] = J[rows], drift[rows], (M[:3, :3], M[:3, 3])
    return DynamicsTerms(q, v, com, momentum[:3] / robot.mass, momentum, A_g, drift_g, jacobians, drifts, placements,
                         quaternion_rotation(q[3:7]), v[3:6].copy(), frames, J, drift, placed)


@kernel(ANY_MATRIX, ANY_VECTOR, ANY_VECTOR)
def _centroidal(Ag, com, v):
    """(A_g, A_g v, c), Shapes (6, nv), (6,), (3,): the tick's centroidal terms in one call.

    Pinocchio's A_g (column-major, any layout) copied row-major for the kernels, the momentum, and
    a copy of the CoM.
    """
    A = np.empty(Ag.shape)
    momentum = np.zeros(6)
    for i in range(6):
        for j in range(v.shape[0]):
            A[i, j] = Ag[i, j]
            momentum[i] += Ag[i, j] * v[j]
    return A, momentum, com.copy()


@kernel(ANY_VECTOR, ANY_VECTOR)
def all_finite(q, v):
    """Whether every entry of q and v (float64, any stride: a caller's view of its own state) is finite."""
    return np.isfinite(q).all() and np.isfinite(v).all()


@kernel(ANY_VECTOR)
def quaternion_rotation(xyzw):
    """The rotation matrix, Shape (3, 3), of a unit quaternion (x, y, z, w): Pinocchio's free-flyer q[3:7].

    The same products as Eigen's (what Pinocchio's forward kinematics gives the base), in one call.
    """
    x, y, z, w = xyzw[0], xyzw[1], xyzw[2], xyzw[3]
    tx, ty, tz = 2.0 * x, 2.0 * y, 2.0 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = 1.0 - (tyy + tzz), txy - twz, txz + twy
    R[1, 0], R[1, 1], R[1, 2] = txy + twz, 1.0 - (txx + tzz), tyz - twx
    R[2, 0], R[2, 1], R[2, 2] = txz - twy, tyz + twx, 1.0 - (txx + tyy)
    return R


@functools.cache
def _zero_acceleration(nv: int) -> np.ndarray:
    """q̈ = 0 for the drift pass, made once per size (read-only: Pinocchio only reads it)."""
    a = np.zeros(nv)
    a.flags.writeable = False
    return a
