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

import time

import numpy as np

from mcwcm.exceptions import InvalidArgument
from mcwcm.robots.configuration import joint_names

from ..control.torques import torque_limits
from .disturbances import StateFeed, perturbed_robot, push_generalised_force
from .log import DT, FRAME_EVERY, TICK_PARTS, SimulationLog
from .loop import MAX_FAILED_TICKS, LoopSetup, SimulationSpan
from .progress import print_progress, steps_with_progress
from .surface_cones import cone_margins, surface_cones
from .welds import CONTACT_KD, CONTACT_KP, ContactWelds

__all__ = ["CONTACT_KD", "CONTACT_KP", "DIVERGED_SPEED", "DT", "FRAME_EVERY", "MAX_FAILED_TICKS", "SLIP_TOL",
           "TICK_PARTS", "ContactWelds", "SimulationLog", "print_progress", "simulate", "surface_cones"]

#: A surface wrench whose cone margin is below -SLIP_TOL (units of the robot's weight) is a
#: violation: a thousandth of the weight, 0.9 N for Talos. The rigid contacts' forces differ from
#: the commanded ones by their drift correction (Baumgarte), tenths of a newton; a corner the
#: controller leaves unloaded (on its pyramid's apex) sees that as a margin of about -3e-4.
SLIP_TOL = 1e-3
#: A joint or base speed above this (rad/s, m/s) means the run has come apart: it stops there.
DIVERGED_SPEED = 100.0


def simulate(loop: LoopSetup, span: SimulationSpan | None = None, progress=None, motor_limits: bool = False) -> SimulationLog:
    """Run the controller in closed loop, welded (see the module docstring; `simulator.Welded` runs this).

    Each step: switch the welds at a phase change (`_enter_phase`), tick the controller on the
    simulated state, step the constrained dynamics, check each surface's wrench in its cone, log,
    integrate (semi-implicit Euler), and stop with a reason when the run cannot go on
    (`stop_reason`).

    Args:
        loop: The robot, the controller (a `WholeBodyController` or TSID's, with torques), the
            `MotionReference` it follows, the contact sets per phase, and optionally the WCMs
            (for the logged margin of the commanded wrench) and the phase names.
        span: How long, from which state, under which disturbances (`SimulationSpan`; None: the
            whole plan from the first stance at rest, undisturbed). The run stops after
            `span.max_failed_ticks` consecutive ticks whose QP failed (the controller has no
            answer: with torque limits, the motors cannot make the motion).
        progress: Called with the fraction done, every 100 steps (None: silent).
        motor_limits: The motors saturate at the URDF's effort limits (else any torque is applied).
    """
    import pinocchio as pin

    span = span or SimulationSpan()
    robot, controller, reference, contact_sets = loop.robot, loop.controller, loop.reference, loop.contact_sets
    wcms, disturbances, start = loop.wcms, span.disturbances, span.start
    if not getattr(controller, "torques", True):
        raise InvalidArgument("the simulation drives the motors: make the controller with torques=True")
    simulated = perturbed_robot(robot, disturbances.model)  # the controller keeps `robot`
    model = simulated.model
    welds = ContactWelds(simulated, model.createData())
    feed, spare = StateFeed(model, disturbances.sensing, DT), model.createData()  # spare: pushes, the true CoM
    t_start, q, v = (0.0, reference.stances[0].q.copy(), np.zeros(model.nv)) if start is None else start
    q, v = np.array(q, dtype=float), np.array(v, dtype=float)
    first = round(t_start / DT)
    steps = round((reference.duration if span.duration is None else span.duration) / DT) - first
    weight, limits = robot.weight, torque_limits(robot)
    log = SimulationLog(phase_names=list(loop.phase_names or map(str, range(len(contact_sets)))),
                        joint_names=joint_names(model))
    phase, cones, failed = -1, {}, 0
    for i in steps_with_progress(steps, progress):
        t = (first + i) * DT
        if reference.phase_at(t) != phase:
            phase = reference.phase_at(t)
            cones = _enter_phase(robot, reference, contact_sets[phase], welds, q, phase, t, log)
        t0 = time.perf_counter()
        command = controller.tick(t, *feed(q, v))
        tick_s = time.perf_counter() - t0
        tau = np.clip(command.tau, -limits, limits) if motor_limits else command.tau
        generalised = np.concatenate([np.zeros(6), tau])
        for push in disturbances.active_pushes(t):
            generalised += push_generalised_force(simulated, spare, q, push)
        a, wrenches = welds.step(q, v, generalised)
        wcm_margin = np.inf if wcms is None else wcms[phase].at(command.terms.com).margin(command.wrench) / weight
        log.record(t, q, v, command, tick_s, cone_margins(cones, wrenches, weight), wcm_margin,
                   np.abs(command.tau) / limits, SLIP_TOL, com=None if feed.exact and disturbances.model.none else _com(model, spare, q))
        if i % FRAME_EVERY == 0:
            log.frames.append((t, q.copy(), {s: (welds.surfaces[s][1], w[:3]) for s, w in wrenches.items()}))
        v = v + a * DT
        q = pin.integrate(model, q, v * DT)
        failed = 0 if command.solved else failed + 1
        reason = stop_reason(q, v, failed, span.max_failed_ticks, command, log)
        if reason is not None:
            log.stopped = (t, reason)
            break
    log.arrays()
    return log


def _com(model, data, q: np.ndarray) -> np.ndarray:
    """The simulated robot's true CoM (what the log tracks when the controller's view or model is off)."""
    import pinocchio as pin

    return np.array(pin.centerOfMass(model, data, q))


def _enter_phase(robot, reference, contact_set, welds: ContactWelds, q: np.ndarray, k: int, t: float,
                 log: SimulationLog) -> dict:
    """Switch the welds to phase k; returns each welded surface's own cone about its weld origin.

    The surfaces phase k leaves are released and the ones it meets welded where they are; how far
    each arrival is from where stance k puts it goes into the log.
    """
    targets = {s: robot.frame_placement(reference.stances[k].q, s)[1] for s in reference.contacts[k]}
    log.arrivals += welds.update(q, reference.contacts[k], targets if k > 0 else {}, t)
    return surface_cones(contact_set, {s: weld[1] for s, weld in welds.surfaces.items()})


def stop_reason(q: np.ndarray, v: np.ndarray, failed: int, max_failed_ticks: int, command, log: SimulationLog) -> str | None:
    """Why the run cannot go on (None: it can): the QP failed too often, or the state diverged.

    q, v: the simulator's state, in its own coordinates (only finiteness and the largest speed count).
    """
    if failed >= max_failed_ticks:
        return f"the QP failed {failed} ticks in a row ({command.step.status})"
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))) or np.abs(v).max() > DIVERGED_SPEED:
        return (f"the state diverged (largest speed {np.abs(v).max():.3g}) after "
                f"{int((~np.asarray(log.solved)).sum())} failed QP ticks")
    return None
