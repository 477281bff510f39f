"""Closed-loop simulation: Pinocchio's constrained forward dynamics at 1 kHz under the controller.

Every step: the controller sees only the simulated (q, v) and returns joint torques; the active
surfaces are rigid constraints (`pinocchio.constraintDynamics`, Baumgarte-stabilised; a patch 6-D,
an edge two 3-D points, see `ContactWelds`), which give the accelerations and the constraint
wrenches; semi-implicit Euler integrates. A run stops early, saying why, when its state diverges
or its controller's QP fails `MAX_FAILED_TICKS` ticks in a row. Contacts
follow the plan: at each phase switch the surfaces that leave are released and the ones that
arrive are welded where their end effector is then (how far that is from the stance it was
sent to is logged). Limbs that are not in contact do not collide with the scene.

Every step's constraint wrench of every surface is checked against the friction cone of that
surface's contacts (the WCM of its own corner pyramids about the surface origin): a negative
margin means the wrench needs a pull or a slip. The log keeps every violation.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from mcwcm.contact_set import ContactSet

from ..control.torques import torque_limits

#: Control and simulation period, seconds (1 kHz).
DT = 1e-3
#: Baumgarte gains of the simulated contacts (s⁻², s⁻¹): pull drift of a welded surface back.
CONTACT_KP, CONTACT_KD = 100.0, 20.0
#: A surface wrench whose cone margin is below -SLIP_TOL (units of the robot's weight) is a
#: violation: a thousandth of the weight, 0.9 N for Talos. The rigid contacts' forces differ from
#: the commanded ones by their drift correction (Baumgarte), tenths of a newton; a corner the
#: controller leaves unloaded (on its pyramid's apex) sees that as a margin of about -3e-4.
SLIP_TOL = 1e-3
#: Consecutive failed QP ticks after which a run stops (0.1 s at 1 kHz).
MAX_FAILED_TICKS = 100
#: The parts of a tick `SimulationLog.tick_parts` keeps, in order.
TICK_PARTS = ("terms", "qp", "forces", "torques")
#: A joint or base speed above this (rad/s, m/s) means the run has come apart: it stops there.
DIVERGED_SPEED = 100.0
#: Every this many steps a frame is kept for the replay (50 Hz).
FRAME_EVERY = 20


@dataclass
class SimulationLog:
    """What a run did, step by step (arrays Shape (steps, ...)).

    Attributes:
        times: Shape (T,), seconds.
        q, v, qdd: Shape (T, nq), (T, nv), (T, nv): each step's state and the commanded q̈.
        phase: Shape (T,), the phase index.
        com, com_reference: Shape (T, 3).
        wcm_margin: Shape (T,): margin of the commanded wrench in the phase's WCM, units of
            the weight (inf where the phase has no rows).
        contact_margin: Shape (T,): the worst surface's cone margin of the simulated wrenches,
            units of the weight (inf with no contact).
        torque_ratio: Shape (T,): max |τ_i| / τ_i,max. torque_joint: Shape (T,), which joint.
        solved: Shape (T,), the QP was solved. distribution_ok: Shape (T,).
        tick_s: Shape (T,), the controller's time per tick.
        tick_parts: Shape (T, 4): its seconds on Pinocchio terms and references, the QP, the force
            distribution and the torques (`Command.timing`).
        violations: (time, surface, margin) of each step with a margin below -SLIP_TOL.
        stopped: None, or (time, reason) when the run ended early (the state diverged).
        arrivals: Per welded surface, {"time", "surface", "position_error", "speed"}.
        frames: (time, q, {surface: (origin, force)}) every FRAME_EVERY steps, for the replay.
        phase_names: The phases' names.
        joint_names: The actuated joints' names.
    """

    times: list = field(default_factory=list)
    q: list = field(default_factory=list)
    v: list = field(default_factory=list)
    qdd: list = field(default_factory=list)
    phase: list = field(default_factory=list)
    com: list = field(default_factory=list)
    com_reference: list = field(default_factory=list)
    wcm_margin: list = field(default_factory=list)
    contact_margin: list = field(default_factory=list)
    torque_ratio: list = field(default_factory=list)
    torque_joint: list = field(default_factory=list)
    torque_ratios_max: list = field(default_factory=list)
    solved: list = field(default_factory=list)
    distribution_ok: list = field(default_factory=list)
    tick_s: list = field(default_factory=list)
    tick_parts: list = field(default_factory=list)
    violations: list = field(default_factory=list)
    arrivals: list = field(default_factory=list)
    frames: list = field(default_factory=list)
    phase_names: list = field(default_factory=list)
    joint_names: list = field(default_factory=list)
    stopped: tuple | None = None

    def arrays(self) -> None:
        """Turn the per-step lists into arrays (done once the run ends)."""
        for name in ("times", "q", "v", "qdd", "phase", "com", "com_reference", "wcm_margin", "contact_margin", "torque_ratio",
                     "torque_joint", "torque_ratios_max", "solved", "distribution_ok", "tick_s", "tick_parts"):
            setattr(self, name, np.asarray(getattr(self, name)))

    @property
    def states(self) -> list:
        """Per step, (q, v, q̈ commanded)."""
        return list(zip(self.q, self.v, self.qdd, strict=True))

    @property
    def tracking_error(self) -> np.ndarray:
        """Shape (T,): |c - c*|, metres."""
        return np.linalg.norm(self.com - self.com_reference, axis=1)

    def summary(self) -> dict:
        """Per phase and overall: tracking, margins, torques, failures, timing (plain data)."""
        phases = []
        for k, name in enumerate(self.phase_names):
            sel = self.phase == k
            if not sel.any():
                continue
            ratios = self.torque_ratios_max[sel].max(axis=0)
            j = int(np.argmax(ratios))
            phases.append({"name": name, "steps": int(sel.sum()),
                           "tracking_error_max_m": float(self.tracking_error[sel].max()),
                           "tracking_error_rms_m": float(np.sqrt(np.mean(self.tracking_error[sel] ** 2))),
                           "wcm_margin_min": _finite(self.wcm_margin[sel].min()),
                           "contact_margin_min": _finite(self.contact_margin[sel].min()),
                           "torque_ratio_max": float(ratios[j]), "torque_joint": self.joint_names[j],
                           "qp_failures": int((~self.solved[sel]).sum()),
                           "distribution_failures": int((~self.distribution_ok[sel]).sum())})
        return {"steps": len(self.times), "duration_s": float(self.times[-1] + DT) if len(self.times) else 0.0,
                "tracking_error_max_m": float(self.tracking_error.max()),
                "tracking_error_rms_m": float(np.sqrt(np.mean(self.tracking_error**2))),
                "contact_margin_min": _finite(self.contact_margin.min()), "violations": len(self.violations),
                "qp_failures": int((~self.solved).sum()), "tick_ms_median": float(np.median(self.tick_s) * 1e3),
                "stopped": None if self.stopped is None else {"time": self.stopped[0], "reason": self.stopped[1]},
                "arrivals": self.arrivals, "phases": phases}


def _finite(x) -> float | None:
    return float(x) if np.isfinite(x) else None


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
                w[3:] += m + np.cross(p - origin, f)
            wrenches[name] = w
        return np.array(a), wrenches


def surface_cones(contact_set: ContactSet, origins: dict) -> dict:
    """Per surface, the WCM of its own contacts about `origins[surface]` (Shape (3,))."""
    out = {}
    for s, origin in origins.items():
        own = [c for c in contact_set if c.surface == s]
        out[s] = ContactSet(own).wcm(origin)
    return out


def simulate(robot, controller, reference, contact_sets, wcms=None, phase_names=None, duration: float | None = None,
             progress=None, max_failed_ticks: int = MAX_FAILED_TICKS) -> SimulationLog:
    """Run the controller in closed loop from the first stance at rest.

    Args:
        robot: The robot.
        controller: A `WholeBodyController` along `reference`.
        reference: The `MotionReference` (its stances and plan).
        contact_sets: Per phase, the `ContactSet` the controller uses.
        wcms: Per phase, its WCM, for the logged margin of the commanded wrench (None: not logged).
        phase_names: Per phase, its name (default: its index).
        duration: Seconds (default: the whole plan).
        progress: Called with the fraction done, every 100 steps (None: silent).
        max_failed_ticks: The run stops after this many consecutive ticks whose QP failed (the
            controller has no answer: with torque limits, the motors cannot make the motion).
    """
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    welds = ContactWelds(robot, data)
    q, v = reference.stances[0].q.copy(), np.zeros(model.nv)
    T = reference.duration if duration is None else duration
    steps = round(T / DT)
    weight = robot.weight
    log = SimulationLog(phase_names=list(phase_names or map(str, range(len(contact_sets)))),
                        joint_names=[model.names[j] for j in range(2, model.njoints)])
    limits = torque_limits(robot)
    phase, cones, failed = -1, {}, 0
    for i in range(steps):
        t = i * DT
        k = reference.phase_at(t)
        if k != phase:
            targets = {s: robot.frame_placement(reference.stances[k].q, s)[1] for s in reference.contacts[k]}
            log.arrivals += welds.update(q, reference.contacts[k], targets if k > 0 else {}, t)
            cones = surface_cones(contact_sets[k], {s: w[1] for s, w in welds.surfaces.items()})
            phase = k
        t0 = time.perf_counter()
        cmd = controller.tick(t, q, v)
        log.tick_s.append(time.perf_counter() - t0)
        log.tick_parts.append([cmd.timing[p] for p in TICK_PARTS])
        a, wrenches = welds.step(q, v, np.concatenate([np.zeros(6), cmd.tau]))
        margins = {s: cones[s].margin(w) / weight for s, w in wrenches.items()}
        worst = min(margins.values(), default=np.inf)
        for s, m in margins.items():
            if m < -SLIP_TOL:
                log.violations.append((t, s, m))
        ratios = np.abs(cmd.tau) / limits
        log.times.append(t)
        log.q.append(q)
        log.v.append(v)
        log.qdd.append(cmd.qdd)
        log.phase.append(k)
        log.com.append(cmd.terms.com)
        log.com_reference.append(cmd.reference.com)
        log.wcm_margin.append(np.inf if wcms is None else wcms[k].at(cmd.terms.com).margin(cmd.wrench) / weight)
        log.contact_margin.append(worst)
        log.torque_ratios_max.append(ratios)
        log.torque_ratio.append(ratios.max())
        log.torque_joint.append(int(np.argmax(ratios)))
        log.solved.append(cmd.solved)
        log.distribution_ok.append(cmd.distribution in ("ok", "qp"))
        if i % FRAME_EVERY == 0:
            log.frames.append((t, q.copy(), {s: (welds.surfaces[s][1], w[:3]) for s, w in wrenches.items()}))
        v = v + a * DT
        q = pin.integrate(model, q, v * DT)
        failed = 0 if cmd.solved else failed + 1
        if failed >= max_failed_ticks:
            log.stopped = (t, f"the QP failed {failed} ticks in a row ({cmd.step.status})")
            break
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))) or np.abs(v).max() > DIVERGED_SPEED:
            log.stopped = (t, f"the state diverged (largest speed {np.abs(v).max():.3g}) after "
                              f"{int((~np.asarray(log.solved)).sum())} failed QP ticks")
            break
        if progress is not None and i % 100 == 0:
            progress(i / steps)
    if progress is not None:
        progress(1.0)
    log.arrays()
    return log


def print_progress(label: str):
    """A progress callback drawing a bar on stderr."""
    def show(fraction: float) -> None:
        n = int(30 * fraction)
        sys.stderr.write(f"\r  {label} [{'#' * n}{'.' * (30 - n)}] {100 * fraction:5.1f} %")
        if fraction >= 0.999:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return show
