"""What a closed-loop run did, step by step: `SimulationLog`, and its per-phase summary."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Control and simulation period, seconds (1 kHz): one logged step each.
DT = 1e-3
#: The parts of a tick `SimulationLog.tick_parts` keeps, in order.
TICK_PARTS = ("terms", "qp", "forces", "torques")
#: The parts of the QP's time a QP that keeps them reports (`WholeBodyQP.timing`), NaN where absent.
QP_PARTS = ("cost", "null_space")
#: Every this many steps a frame is kept for the replay (50 Hz).
FRAME_EVERY = 20
#: Where trouble begins (`SimulationLog.onset`): the CoM this far from the tracked reference,
#: metres. MuJoCo calls a CoM 10 cm off the motion a fall; the shipped scenarios stay under 5 cm.
TRACKING_ALARM = 0.1
#: ... or the commanded wrench this far outside the phase's WCM, units of the weight: the QP keeps
#: it inside to its own tolerance (about 1e-8), so a thousandth is a wrench the contacts cannot give.
#: Only ticks whose QP solved count: a failed tick's fallback command is counted as a QP failure.
MARGIN_ALARM = 1e-3
#: A contact is made on its target when its surface arrives this close to where the stance puts it,
#: metres: the closed loop takes the contact where the surface is, and a centimetre moves a sole's
#: support edge by less than the CoM travel the edge margin keeps (about 1.3 cm; `mcwcm.margins`).
ARRIVAL_TOL = 0.01


@dataclass
class SimulationLog:
    """What a run did, step by step (arrays Shape (steps, ...)).

    Attributes:
        times: Shape (T,), seconds.
        q, v, qdd: Shape (T, nq), (T, nv), (T, nv): each step's state and the commanded q̈.
        phase: Shape (T,), the phase index.
        com, com_reference: Shape (T, 3): the CoM, and the motion's reference for it. With an MPC
            that is the motion's own (`Command.plan_reference`), not the re-plan, which starts
            from the measured CoM and so is always near it: both controllers are measured
            against the same motion.
        com_command: Shape (T, 3): the CoM the QP tracked (the re-plan's, with an MPC).
        wcm_margin: Shape (T,): margin of the commanded wrench in the phase's WCM, units of
            the weight (inf where the phase has no rows).
        contact_margin: Shape (T,): the worst surface's cone margin of the simulated wrenches,
            units of the weight (inf with no contact).
        torque_ratio: Shape (T,): max |τ_i| / τ_i,max. torque_joint: Shape (T,), which joint.
        solved: Shape (T,), the QP was solved. distribution_ok: Shape (T,).
        tick_s: Shape (T,), the controller's time per tick.
        qp_parts: Shape (T, 2): of the QP's seconds, those on its cost and the contacts' null space
            (`QP_PARTS`; NaN for a controller whose QP does not time them).
        qp_status: Shape (T,): the QP's status name each tick (e.g. ``KKT_CERTIFIED``).
        tick_parts: Shape (T, 4): its seconds on Pinocchio terms and references, the QP, the force
            distribution and the torques (`Command.timing`).
        violations: (time, surface, margin) of each step with a margin below -SLIP_TOL.
        stopped: None, or (time, reason) when the run ended early (the state diverged).
        arrivals: Per welded surface, {"time", "surface", "position_error", "speed"}.
        frames: (time, q, {surface: (origin, force)}) every FRAME_EVERY steps, for the replay.
        phase_names: The phases' names.
        joint_names: The actuated joints' names.
        simulator: ``"pinocchio"`` (welded contacts) or ``"mujoco"``.
        slip: Shape (T,), metres: the largest tangential drift of a planned contact surface in
            contact since it touched in its phase (MuJoCo; empty for the welded simulator, where
            nothing can slip).
        slip_surfaces: Per step, surface -> its drift (MuJoCo).
        grazes: Shape (T,): the largest contact force on a link other than a surface, units of
            the weight (MuJoCo; empty for the welded simulator).
        fell: None, or (time, what happened) when the robot fell (MuJoCo).
        softened: Shape (T,): 0, or how far (rad s⁻²) the tick's answer left a joint's bound on
            q̈ because the hard bounds could not be met (`QPStep.softened`).
    """

    times: list = field(default_factory=list)
    q: list = field(default_factory=list)
    v: list = field(default_factory=list)
    qdd: list = field(default_factory=list)
    phase: list = field(default_factory=list)
    com: list = field(default_factory=list)
    com_reference: list = field(default_factory=list)
    com_command: list = field(default_factory=list)
    wcm_margin: list = field(default_factory=list)
    contact_margin: list = field(default_factory=list)
    torque_ratio: list = field(default_factory=list)
    torque_joint: list = field(default_factory=list)
    torque_ratios_max: list = field(default_factory=list)
    solved: list = field(default_factory=list)
    distribution_ok: list = field(default_factory=list)
    tick_s: list = field(default_factory=list)
    tick_parts: list = field(default_factory=list)
    qp_parts: list = field(default_factory=list)
    qp_status: list = field(default_factory=list)
    violations: list = field(default_factory=list)
    arrivals: list = field(default_factory=list)
    frames: list = field(default_factory=list)
    phase_names: list = field(default_factory=list)
    joint_names: list = field(default_factory=list)
    stopped: tuple | None = None
    simulator: str = "pinocchio"
    slip: list = field(default_factory=list)
    slip_surfaces: list = field(default_factory=list)
    grazes: list = field(default_factory=list)
    fell: tuple | None = None
    softened: list = field(default_factory=list)

    def record(self, t: float, q: np.ndarray, v: np.ndarray, command, tick_s: float, margins: dict, wcm_margin: float,
               torque_ratios: np.ndarray, slip_tol: float, com: np.ndarray | None = None) -> None:
        """Append one step.

        Args:
            t: Seconds.
            q: Shape (nq,), the simulated state.
            v: Shape (nv,).
            command: Its `Command` for this step.
            tick_s: The controller's seconds on this tick.
            margins: Surface -> cone margin of its simulated wrench, units of the weight.
            wcm_margin: The commanded wrench's margin in the phase's WCM, units of the weight.
            torque_ratios: Shape (nv - 6,): |τ_i| / τ_i,max.
            slip_tol: A margin below -slip_tol is kept as a violation.
            com: Shape (3,): the true CoM, where the controller's view of it (`command.terms`)
                is not (sensor noise, a delay); None: the controller's.
        """
        self.times.append(t)
        self.q.append(q)
        self.v.append(v)
        self.qdd.append(command.qdd)
        self.phase.append(command.phase)
        self.com.append(command.terms.com if com is None else com)
        self.com_reference.append(command.plan_reference.com)
        self.com_command.append(command.reference.com)
        self.wcm_margin.append(wcm_margin)
        self.contact_margin.append(min(margins.values(), default=np.inf))
        self.violations += [(t, surface, m) for surface, m in margins.items() if m < -slip_tol]
        self.torque_ratios_max.append(torque_ratios)
        self.torque_ratio.append(torque_ratios.max())
        self.torque_joint.append(int(np.argmax(torque_ratios)))
        self.solved.append(command.solved)
        self.softened.append(command.softened)
        self.distribution_ok.append(command.distribution in ("ok", "qp"))
        self.tick_s.append(tick_s)
        self.tick_parts.append([command.timing[p] for p in TICK_PARTS])
        self.qp_parts.append([command.timing.get(p, np.nan) for p in QP_PARTS])
        self.qp_status.append(command.status)

    def arrays(self) -> None:
        """Turn the per-step lists into arrays (done once the run ends)."""
        for name in ("times", "q", "v", "qdd", "phase", "com", "com_reference", "com_command", "wcm_margin", "contact_margin",
                     "torque_ratio", "torque_joint", "torque_ratios_max", "solved", "distribution_ok", "tick_s", "tick_parts", "qp_parts",
                     "qp_status",
                     "slip", "grazes", "softened"):
            setattr(self, name, np.asarray(getattr(self, name)))

    @property
    def states(self) -> list:
        """Per step, (q, v, q̈ commanded)."""
        return list(zip(self.q, self.v, self.qdd, strict=True))

    @property
    def tracking_error(self) -> np.ndarray:
        """Shape (T,): |c - c*|, metres, c* the motion's reference (`com_reference`)."""
        return np.linalg.norm(self.com - self.com_reference, axis=1)

    def onset(self) -> dict | None:
        """The first step where the run left what its contacts allow, or None.

        That is the first step whose tracking error passes `TRACKING_ALARM` or whose commanded
        wrench (the QP's own answer) leaves the WCM by more than `MARGIN_ALARM`: where a failure that shows up later (QP
        failures, a diverged state, a fall) began. ``{"time", "phase", "phase_name", "reason"}``.
        """
        if not len(self.times):
            return None
        error, margin = self.tracking_error, np.where(self.solved, self.wcm_margin, np.inf)
        bad = np.flatnonzero((error > TRACKING_ALARM) | (margin < -MARGIN_ALARM))
        if not bad.size:
            return None
        i = int(bad[0])
        k = int(self.phase[i])
        if margin[i] < -MARGIN_ALARM:
            reason = f"the commanded wrench left the phase's WCM by {-margin[i]:.3g} x weight"
        else:
            reason = f"the CoM was {error[i] * 1e3:.0f} mm from its reference (more than {TRACKING_ALARM * 1e3:g} mm)"
        return {"time": float(self.times[i]), "phase": k, "phase_name": self.phase_names[k], "reason": reason}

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
                           "slip_max_m": float(self.slip[sel].max()) if len(self.slip) else None,
                           "graze_max": float(self.grazes[sel].max()) if len(self.grazes) else None,
                           "distribution_failures": int((~self.distribution_ok[sel]).sum())})
        return {"steps": len(self.times), "duration_s": float(self.times[-1] + DT) if len(self.times) else 0.0,
                "tracking_error_max_m": float(self.tracking_error.max()),
                "tracking_error_rms_m": float(np.sqrt(np.mean(self.tracking_error**2))),
                "contact_margin_min": _finite(self.contact_margin.min()), "violations": len(self.violations),
                "qp_failures": int((~self.solved).sum()), "softened_ticks": int((self.softened > 0).sum()),
                "tick_ms_median": float(np.median(self.tick_s) * 1e3),
                "stopped": None if self.stopped is None else {"time": self.stopped[0], "reason": self.stopped[1]},
                "simulator": self.simulator, "fell": None if self.fell is None else {"time": self.fell[0], "reason": self.fell[1]},
                "arrivals": self.arrivals, "onset": self.onset(), "phases": phases}


def _finite(x) -> float | None:
    return float(x) if np.isfinite(x) else None
