"""A robot model from Pinocchio: CoM, mass, frames, centroidal momentum and contact sets for q."""

from __future__ import annotations

import numpy as np

from mcwcm.contact_set import ContactSet
from mcwcm.contacts import Contact
from mcwcm.exceptions import InvalidConfiguration, InvalidContact, UnknownName
from mcwcm.validation import real_array
from mcwcm.wcm import weight

from .configuration import BASE_NQ, JointBounds, joint_position_limits, joint_positions
from .description import ACCELERATION_LIMIT
from .surfaces import SURFACE_TO_CONTACT, RobotSurface

#: A configuration's free-flyer quaternion must have unit norm to this: Pinocchio normalises
#: nothing, and a quaternion off by 1e-6 scales every placement by that much.
QUATERNION_NORM_TOL = 1e-6


class Robot:
    """A floating-base robot (Pinocchio model) with named end-effector surfaces.

    Every query takes the configuration q (Shape (nq,), Pinocchio's convention: base position,
    base quaternion x y z w, joint angles) and answers in the world frame, SI units. The surfaces
    are added to the model as operational frames under their own names, so Pinocchio places them.

    Attributes:
        name: The robot's name.
        model: The `pinocchio.Model` (with the surface frames added).
        collision_model: Its collision `pinocchio.GeometryModel`.
        visual_model: Its visual `pinocchio.GeometryModel`, or None if not loaded.
        q_reference: Shape (nq,): the reference configuration (from the robot's description).
        urdf: The URDF file the model was built from (with a free-flyer root), or None: what a
            peer in another environment (TSID) builds the same model from.
        acceleration_limit: The joints' acceleration bound, rad s⁻² (the URDF gives none; the
            robot's description does).
        root_link: The link the free flyer carries (Talos: ``base_link``, G1: ``pelvis``).
    """

    def __init__(self, name: str, model, collision_model, surfaces: list[RobotSurface], q_reference, visual_model=None,
                 urdf: str | None = None, acceleration_limit: float = ACCELERATION_LIMIT) -> None:
        import pinocchio as pin

        self.name, self.urdf, self.acceleration_limit = name, urdf, float(acceleration_limit)
        self.model = model
        self.collision_model = collision_model
        self.visual_model = visual_model
        self._surfaces = {s.name: s for s in surfaces}
        self._frame_ids: dict[str, int] = {}  # filled as frames are asked for (a control tick asks often)
        for s in surfaces:
            parent = model.frames[self.frame_id(s.frame)]
            placement = parent.placement * pin.SE3(np.array(s.rotation_local), np.array(s.position_local))
            model.addFrame(pin.Frame(s.name, parent.parentJoint, model.getFrameId(s.frame), placement, pin.FrameType.OP_FRAME))
        self.data = model.createData()
        self.q_reference = self.configuration(q_reference)
        self.q_reference.flags.writeable = False
        self.mass = float(pin.computeTotalMass(model))
        self.weight = weight(self.mass)  # N: the unit contact margins are stated in
        root = next(f for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == 1)
        self.root_link = root.name
        self._pin = pin

    @property
    def nq(self) -> int:
        """Size of a configuration vector."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Size of a velocity vector (degrees of freedom)."""
        return self.model.nv

    @property
    def joint_bounds(self) -> JointBounds:
        """The model's joint limits (position, velocity, effort), the free-flyer's entries dropped: a read-only copy."""
        return JointBounds.of(self.model)

    @property
    def surfaces(self) -> dict[str, RobotSurface]:
        """The end-effector surfaces by name."""
        return dict(self._surfaces)

    def surface(self, name: str) -> RobotSurface:
        """The surface called `name`. Raises UnknownName, listing the surfaces, if there is none."""
        try:
            return self._surfaces[name]
        except (KeyError, TypeError):
            raise UnknownName(f"{self.name} has no surface {name!r}; its surfaces are {sorted(self._surfaces)}") from None

    def frame_id(self, name: str) -> int:
        """Pinocchio's index of the frame `name`. Raises UnknownName if the model has no such frame."""
        fid = self._frame_ids.get(name) if isinstance(name, str) else None
        if fid is None:
            if not isinstance(name, str) or not self.model.existFrame(name):
                raise UnknownName(f"{self.name} has no frame {name!r} (see robot.model.frames for the {self.model.nframes} frames)")
            fid = self._frame_ids[name] = self.model.getFrameId(name)
        return fid

    def configuration(self, q) -> np.ndarray:
        """Q as a checked float array: Shape (nq,), finite, unit base quaternion, within joint limits."""
        q = np.array(real_array(q, (self.nq,), "q", InvalidConfiguration))
        norm = np.linalg.norm(q[3:7])
        if abs(norm - 1.0) > QUATERNION_NORM_TOL:
            raise InvalidConfiguration(f"q[3:7] (the base quaternion) must have unit norm, got norm {norm:.9g}")
        lower, upper = joint_position_limits(self.model)
        bad = np.flatnonzero((joint_positions(q) < lower - 1e-9) | (joint_positions(q) > upper + 1e-9))
        if bad.size:
            j = int(bad[0]) + BASE_NQ
            name = self.joint_name_of_q(j)
            raise InvalidConfiguration(f"q[{j}] ({name}) must be within [{self.model.lowerPositionLimit[j]:.4g}, "
                                 f"{self.model.upperPositionLimit[j]:.4g}], got {q[j]:.6g}")
        return q

    def with_joints(self, q, angles: dict[str, float]) -> np.ndarray:
        """A copy of q with the named revolute joints set, radians (e.g. ``{"leg_left_4_joint": 1.2}``).

        Raises:
            UnknownName: A joint does not exist.
            InvalidConfiguration: The result is off a joint limit.
        """
        q = self.configuration(q).copy()
        for name, angle in angles.items():
            if not self.model.existJointName(name):
                raise UnknownName(f"robot {self.name!r} has no joint {name!r}")
            q[self.model.joints[self.model.getJointId(name)].idx_q] = angle
        return self.configuration(q)

    def joint_name_of_q(self, index: int) -> str:
        """The name of the joint that q[index] belongs to."""
        for j in range(1, self.model.njoints):
            start = self.model.joints[j].idx_q
            if start <= index < start + self.model.joints[j].nq:
                return self.model.names[j]
        raise IndexError(index)

    def _update(self, q) -> None:
        q = self.configuration(q)
        self._pin.framesForwardKinematics(self.model, self.data, q)

    def frame_origins(self, q) -> np.ndarray:
        """Every frame's origin for q, world frame. Shape (frames, 3).

        q is not checked against the joint limits: this serves drawing, where a simulated q may
        graze a limit by a milliradian.
        """
        self._pin.framesForwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return np.array([M.translation for M in self.data.oMf])

    def frame_placement(self, q, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Rotation Shape (3, 3) and position Shape (3,) of a frame (or surface), world frame."""
        fid = self.frame_id(name)
        self._update(q)
        M = self.data.oMf[fid]
        return M.rotation.copy(), M.translation.copy()

    def com(self, q) -> np.ndarray:
        """The centre of mass, Shape (3,), world frame, metres."""
        return np.array(self._pin.centerOfMass(self.model, self.data, self.configuration(q)))

    def centroidal_momentum_matrix(self, q) -> np.ndarray:
        """A_G(q), Shape (6, nv): [linear momentum; angular momentum about the CoM] = A_G v."""
        return np.array(self._pin.computeCentroidalMap(self.model, self.data, self.configuration(q)))

    def surface_corners(self, q, name: str) -> np.ndarray:
        """The contact points of a surface, Shape (c, 3), world frame."""
        R, p = self.frame_placement(q, self.surface(name).name)
        return self.surface(name).corners @ R.T + p

    def contacts(self, q, surfaces: dict, sides: int = 4) -> list[Contact]:
        """Point contacts at the corners of the given surfaces, where Pinocchio places them for q.

        Args:
            q: Shape (nq,).
            surfaces: Surface name -> (normal, mu): the normal (Shape (3,), world frame, into the
                robot) of the scene surface it touches, or None to take the robot surface's own
                inward normal; mu > 0.
            sides: Pyramid sides of every contact.

        Returns:
            One contact per corner, named ``surface[i]``, with the surface's name as `Contact.surface`.
            Its rotation has the normal as third column and the robot surface's x axis, projected
            onto the contact plane, as first. The corners are placed by that same rotation about
            the surface frame's origin (not by the link's own rotation, 1e-8 off the scene's
            normal after IK), so each surface's corners lie exactly in one plane normal to it.
        """
        self._update(q)
        out = []
        for name, (normal, mu) in surfaces.items():
            surface = self.surface(name)
            M = self.data.oMf[self.frame_id(name)]
            R = M.rotation @ SURFACE_TO_CONTACT
            if normal is not None:
                R = _frame_with_normal(R[:, 0], normal, R[:, 1], f"{name}.normal")
            # the corners from the same frame as the normal: the link's origin and the contact frame
            # (R Sᵀ is the surface frame turned onto the scene's normal), so that they are coplanar
            # and the pyramids' axes normal to their plane to rounding, not to the IK's 1e-8
            for i, corner in enumerate(surface.corners @ (R @ SURFACE_TO_CONTACT.T).T + M.translation):
                out.append(Contact(corner, R, mu, sides, f"{name}[{i}]", field_prefix=f"{name}[{i}]", surface=name))
        return out

    def contact_set(self, q, surfaces: dict, sides: int = 4) -> ContactSet:
        """`contacts` as a `mcwcm.ContactSet`."""
        return ContactSet(self.contacts(q, surfaces, sides))


def _frame_with_normal(tangent: np.ndarray, normal, fallback: np.ndarray, field: str) -> np.ndarray:
    """A rotation whose third column is `normal` and whose first is `tangent` projected off it."""
    n = np.asarray(normal, dtype=float)
    norm = np.linalg.norm(n)
    if not np.isfinite(norm) or norm < 1e-9:
        raise InvalidContact(f"{field} must be a finite non-zero vector, got {normal!r}")
    n = n / norm
    t = tangent - (tangent @ n) * n
    if np.linalg.norm(t) < 1e-6:
        t = fallback - (fallback @ n) * n
    t /= np.linalg.norm(t)
    return np.column_stack([t, np.cross(n, t), n])
