"""The simulated contacts: each surface in contact welded where it arrived, as Pinocchio rigid constraints."""

from __future__ import annotations

import numpy as np

from mcwcm.linalg import cross3

#: Baumgarte gains of the simulated contacts (s⁻², s⁻¹): pull drift of a welded surface back.
CONTACT_KP, CONTACT_KD = 100.0, 20.0


class ContactWelds:
    """The simulated contacts of the surfaces in contact.

    A surface patch (3 or more corners) is a rigid 6-D constraint on its frame: it resists any
    wrench, and the cone check decides whether its contacts could produce it. An edge (2
    corners, a sole's front edge on a wall) is a 3-D point constraint at each corner: it can
    roll about itself, as a real edge does, so no moment about its line ever appears.
    """

    def __init__(self, robot, data) -> None:
        import pinocchio as pin

        self._pin, self.robot, self.data = pin, robot, data
        self.surfaces: dict = {}  # name -> (constraint models, weld origin, corners or None)
        self._models = pin.StdVec_RigidConstraintModel()
        self._datas = pin.StdVec_RigidConstraintData()
        self.settings = pin.ProximalSettings(1e-12, 1e-12, 1e-10, 3)

    def update(self, q: np.ndarray, surfaces, targets: dict, t: float) -> list:
        """Keep the surfaces that stay, weld the new ones where they are; returns the arrivals."""
        pin, model = self._pin, self.robot.model
        pin.framesForwardKinematics(model, self.data, q)
        arrivals = []
        kept = {s: w for s, w in self.surfaces.items() if s in surfaces}
        for s in surfaces:
            if s in kept:
                continue
            fid = self.robot.frame_id(s)
            frame, M = model.frames[fid], self.data.oMf[fid]
            corners = self.robot.surface(s).corners
            if corners.shape[0] == 2:
                models = [self._constraint(pin.ContactType.CONTACT_3D, frame, pin.SE3(np.eye(3), c), M)
                          for c in corners]
                kept[s] = (models, M.translation.copy(), corners @ M.rotation.T + M.translation)
            else:
                kept[s] = ([self._constraint(pin.ContactType.CONTACT_6D, frame, pin.SE3.Identity(), M)],
                           M.translation.copy(), None)
            if s in targets:
                arrivals.append({"time": t, "surface": s, "position_error": float(np.linalg.norm(M.translation - targets[s]))})
        self.surfaces = kept
        self._models = pin.StdVec_RigidConstraintModel()
        self._datas = pin.StdVec_RigidConstraintData()
        for models, _, _ in kept.values():
            for cm in models:
                self._models.append(cm)
                self._datas.append(cm.createData())
        pin.initConstraintDynamics(model, self.data, self._models, self._datas)
        return arrivals

    def _constraint(self, kind, frame, offset, M):
        """A constraint holding the point `offset` (in the surface frame) where it is now."""
        pin = self._pin
        local = frame.placement * offset
        cm = pin.RigidConstraintModel(kind, self.robot.model, frame.parentJoint, local, 0, M * offset,
                                      pin.ReferenceFrame.LOCAL)
        cm.setBaumgarteCorrectorParameters(pin.BaumgarteCorrectorParameters(CONTACT_KP, CONTACT_KD))
        return cm

    def step(self, q, v, tau) -> tuple[np.ndarray, dict]:
        """Accelerations Shape (nv,) and each surface's wrench on the robot.

        The wrenches: {name: Shape (6,)}, world axes, moments about the surface's weld origin.
        """
        pin = self._pin
        a = pin.constraintDynamics(self.robot.model, self.data, q, v, tau, self._models, self._datas, self.settings)
        wrenches = {}
        datas = iter(self._datas)
        for name, (models, origin, _) in self.surfaces.items():
            w = np.zeros(6)
            for _ in models:
                cd = next(datas)
                R, p = cd.oMc1.rotation, cd.oMc1.translation
                f, m = R @ cd.contact_force.linear, R @ cd.contact_force.angular
                w[:3] += f
                w[3:] += m + cross3(p - origin, f)
            wrenches[name] = w
        return np.array(a), wrenches
