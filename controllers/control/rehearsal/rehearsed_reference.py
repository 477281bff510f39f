"""The controller's references taken from a `Rehearsal`: what the rehearsed robot did, tick by tick.

Between two rehearsal ticks i and i + 1 the rehearsed robot moved with constant q̈ (its own
integration), so at t = t_i + τ:

    joints    q_j = q_i + v_i τ + ½ a_i τ²,  q̇_j = v_i + a_i τ,  q̈_j = a_i
    base      R = R_i Exp(ω_i τ + ½ α_i τ²) (ω, α the base's own-frame rates), world rates R ω, R α
    CoM, swinging surfaces: their position, velocity and acceleration at tick i (computed once,
              `__init__`), carried forward the same way

so the references are continuous in position and velocity, and each is what the rehearsed robot
did. The CoM reference is the rehearsal's, not the plan's: where the rehearsed robot kept off the
scene or a joint limit at the cost of the CoM, that is the CoM the controller can follow (the
rehearsal's `com_deviation_m` says by how much it left the plan). The angular momentum rate is
the plan's; the contacts and their anchors are `MotionReference`'s (`start_phase`).
"""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import joint_positions, joint_rows

from ..motion_reference import FrameReference, MotionReference, Reference, base_rotation


class RehearsedReference(MotionReference):
    """References along a `Rehearsal` (see the module docstring).

    Args:
        robot: The robot.
        stances: Per phase, its stance.
        plan: The CoM `Plan` the rehearsal followed.
        rehearsal: The `Rehearsal`.
    """

    def __init__(self, robot, stances, plan, rehearsal) -> None:
        super().__init__(robot, stances, plan)
        # its own Data: after centerOfMass(q, v, a) Pinocchio's computeCentroidalMapTimeVariation on
        # the same Data returns a wrong Ȧ_g v until the next centerOfMass(q, v, 0) (73 N m/s seen),
        # and the controller's dynamics_terms uses the robot's
        pin, model = self._pin, robot.model
        data = model.createData()
        self.rehearsal = rehearsal
        swinging = sorted({s for k in range(len(self.stances)) for s in self.swing_surfaces(k)})
        frames = {s: robot.frame_id(s) for s in swinging}
        self._com, self._frames = [], {s: [] for s in swinging}
        world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        for q, v, a in zip(rehearsal.q, rehearsal.v, rehearsal.a, strict=True):
            pin.forwardKinematics(model, data, q, v, a)
            pin.updateFramePlacements(model, data)
            pin.centerOfMass(model, data, q, v, a)
            self._com.append((data.com[0].copy(), data.vcom[0].copy(), data.acom[0].copy()))
            for s, fid in frames.items():
                M = data.oMf[fid]
                self._frames[s].append((M.rotation.copy(), M.translation.copy(),
                                        pin.getFrameVelocity(model, data, fid, world).vector.copy(),
                                        pin.getFrameClassicalAcceleration(model, data, fid, world).vector.copy()))

    def com_state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The rehearsed CoM (c, ċ, c̈) at any t, Shape (3,) each (what an MPC tracks; held after the end)."""
        i, tau = self.rehearsal.state(min(t, float(self.rehearsal.times[-1])))
        c, c_dot, c_ddot = self._com[i]
        return c + c_dot * tau + 0.5 * c_ddot * tau**2, c_dot + c_ddot * tau, c_ddot

    def at(self, t: float) -> Reference:
        """The references at t (call `start_phase` when a phase begins, as for `MotionReference`)."""
        pin = self._pin
        k = self.started_phase(t)
        l_dot = self.plan.sample(t)[3]
        i, tau = self.rehearsal.state(t)
        q, v, a = self.rehearsal.q[i], self.rehearsal.v[i], self.rehearsal.a[i]
        B = base_rotation(q) @ pin.exp3(v[3:6] * tau + 0.5 * a[3:6] * tau**2)
        velocity, acceleration = np.zeros(6), np.zeros(6)
        velocity[3:], acceleration[3:] = B @ (v[3:6] + a[3:6] * tau), B @ a[3:6]
        swings = {}
        for s in self.swing_surfaces(k):
            R, p, vel, acc = self._frames[s][i]
            swings[s] = FrameReference(pin.exp3(vel[3:] * tau + 0.5 * acc[3:] * tau**2) @ R, p + vel[:3] * tau + 0.5 * acc[:3] * tau**2,
                                       vel + acc * tau, acc)
        c, c_dot, c_ddot = self.com_state(t)
        qj, vj, aj = joint_positions(q), joint_rows(v), joint_rows(a)
        return Reference(k, c, c_dot, c_ddot, l_dot,
                         qj + vj * tau + 0.5 * aj * tau**2, vj + aj * tau, aj,
                         FrameReference(B, np.zeros(3), velocity, acceleration), swings, self.contacts[k], self._anchors)
