"""Keeping the robot out of the scene, as rows on q̈: every mesh vertex near a block gets a damped approach.

For a vertex x of a link and the block nearest it, δ = limit - depth(x) is how far it may still
go in (metres; depth < 0 outside, `Scene.depth_within`), along the block's way out u. Its rate is
δ̇ = u · ẋ and its acceleration u · (J_x q̈ + ẍ₀), with ẍ₀ the vertex's acceleration at q̈ = 0
(a₀ + α₀ × r + ω × (ω × r) from the link's drift). The row

    u · J_x q̈  >=  -u · ẍ₀ - Kp δ - Kd δ̇        (capped at `MAX_PUSH` m/s²)

lets δ fall towards 0 as a critically damped spring and no further, and pushes a vertex already
past its limit back out. Only vertices within `band` of their limit get a row.

Limits, per link and phase (the stance solver's rule, `stance_problem`): the links that carry a
contact surface have no rows (their pose is the contact's); the links next to a contact (the
ones they carry and `NEIGHBOUR_LINKS` before them) may lie `NEIGHBOUR_DEPTH` deep, as the
stances leave them on the scene; those next to a swinging surface may touch (`PUSH_DEPTH`); every
other link keeps `clearance` out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.linalg import cross3, cross_rows
from mcwcm.robots.mesh_vertices import mesh_vertices
from mcwcm.robots.stance_problem import PUSH_DEPTH, neighbourhood

#: How deep the links next to a contact may lie, metres: the stances leave a forearm along the
#: wall its palm is on up to 0.6 mm into the block, and a row that pushed it out would fight the
#: contact.
NEIGHBOUR_DEPTH = 2e-3
#: The most a row asks to push a vertex back out, m/s²: a vertex found deep (a dropped row,
#: a landing) comes out over a few ticks instead of in one jerk.
MAX_PUSH = 5.0


@dataclass(frozen=True, eq=False)
class Approach:
    """The vertices near their limits at one state, one row each.

    Attributes:
        vertex: Shape (m,): their indices in `MeshVertices.world`'s order.
        limit: Shape (m,): how deep each may go, metres.
        delta: Shape (m,): δ = limit - depth, metres. rate: Shape (m,): δ̇, m/s.
        C: Shape (m, nv): u · J_x, so that δ̈ = C q̈ + drift. drift: Shape (m,): u · ẍ₀, m/s².
    """

    vertex: np.ndarray
    limit: np.ndarray
    delta: np.ndarray
    rate: np.ndarray
    C: np.ndarray
    drift: np.ndarray


class SceneClearance:
    """The scene rows for one robot and scene (see the module docstring).

    Args:
        robot: The robot (its collision meshes).
        scene: The `Scene`.
        clearance: Metres every link not next to a contact keeps out of the blocks.
        band: Metres beyond its limit within which a vertex gets a row.
        gains: (Kp s⁻², Kd s⁻¹) of the approach.
    """

    def __init__(self, robot, scene, clearance: float, band: float, gains: tuple[float, float]) -> None:
        self.robot, self.scene = robot, scene
        self.clearance, self.band, self.gains = clearance, band, gains
        self.vertices = mesh_vertices(robot)
        self._limit = self._checked = None
        self._unchecked_landing = np.zeros(len(self.vertices.owner), dtype=bool)

    def neighbour_joints(self, contact_joints, swing_joints) -> set[int]:
        """The joints whose links may come nearer than `clearance`: those at and next to a contact or a swinging surface."""
        return self._near(contact_joints) | self._near(swing_joints)

    def _near(self, joints) -> set[int]:
        model = self.robot.model
        return neighbourhood(model, joints)

    def set_phase(self, contact_joints, swing_joints) -> None:
        """The links carrying this phase's contacts and its swinging surfaces (joint indices)."""
        owner = self.vertices.owner
        contact_near, swing_near = self._near(contact_joints), self._near(swing_joints)
        self._limit = np.where(np.isin(owner, sorted(contact_near)), NEIGHBOUR_DEPTH,
                               np.where(np.isin(owner, sorted(swing_near)), PUSH_DEPTH, -self.clearance))
        self._checked = ~np.isin(owner, sorted(contact_joints))
        # while a surface lands, its own link may meet the target: its rows are dropped then
        self._unchecked_landing = np.isin(owner, sorted(swing_joints))

    def rows(self, data, landing: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """C q̈ >= d for the vertices near their limits: Shape (m, nv), (m,).

        `data` must hold forward kinematics at (q, v, q̈ = 0) and the joint Jacobians
        (`dynamics_terms` leaves it so). `landing`: the swinging surfaces' own links get no rows.
        """
        kp, kd = self.gains
        r = self.approach(data, landing)
        return r.C, np.minimum(-r.drift - kp * r.delta - kd * r.rate, MAX_PUSH)

    def approach(self, data, landing: bool = False) -> Approach:
        """The vertices near their limits and their δ, δ̇, and δ̈'s terms (`rows`' arguments)."""
        import pinocchio as pin

        model = self.robot.model
        found = self.vertices.near(data, self.scene, self.band + self.clearance)
        points, out, index = found.points, found.out, found.index
        checked = self._checked & ~self._unchecked_landing if landing else self._checked
        limit = self._limit[index]
        near = np.flatnonzero((found.depth > limit - self.band) & checked[index])  # into `found`'s arrays
        owner = self.vertices.owner[index]
        picked, C, drift, rate = [], [np.zeros((0, model.nv))], [], []  # picked: positions in `found`'s arrays
        for j in np.unique(owner[near]):
            mine = near[owner[near] == j]
            j = int(j)
            J = pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED)
            R, origin = data.oMi[j].rotation, data.oMi[j].translation
            v_local, a_local = data.v[j], data.a[j]
            omega, alpha = R @ v_local.angular, R @ a_local.angular
            a_origin = R @ (a_local.linear + cross3(v_local.angular, v_local.linear))  # classical
            r = points[mine] - origin
            u = out[mine]
            picked.append(mine)
            C.append(u @ J[:3] + cross_rows(r, u) @ J[3:])
            rate.append(np.einsum("ij,ij->i", u, R @ v_local.linear + cross_rows(omega, r)))
            drift.append(np.einsum("ij,ij->i", u, a_origin + cross_rows(alpha, r) + cross_rows(omega, cross_rows(omega, r))))
        picked = np.concatenate(picked) if picked else np.zeros(0, dtype=int)
        return Approach(index[picked], limit[picked], limit[picked] - found.depth[picked],
                        np.concatenate(rate) if rate else np.zeros(0), np.vstack(C),
                        np.concatenate(drift) if drift else np.zeros(0))
