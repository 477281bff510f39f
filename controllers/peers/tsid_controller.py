"""TSID as a whole-body controller beside ours: the same stances, contacts, tasks and gains.

`TSIDController` has `WholeBodyController`'s `tick(t, q, v) -> Command`, so the simulator runs it
unchanged. TSID itself runs in its own environment (`tsid_environment`), in a server process
(`tsid_server`) this class starts and talks to each tick. The tick's `timing` is the work TSID's
tick does: ``terms`` is the references along the plan and the q̈ bounds (computed here, as our
tick computes them) plus, measured in the server, setting them and `computeProblemData`; ``qp``
the HQP solve (eiquadprog, `SolverHQuadProgFast`); ``forces`` reading q̈, τ and the forces out;
``torques`` 0 (TSID's τ comes with its solve). The pipe, the pickling and this process's own
Pinocchio terms (for the simulator's log and the phase switch) are not counted.

How the problem maps onto TSID's:
- each contact surface is a `Contact6d` on a frame added at the surface, its z the contacts'
  normal and its x their tangent; its 4 points are the surface's corners (an edge's 2 corners
  twice: the same cone). TSID's friction pyramid bounds each tangential component by μ' f_n;
  with μ' = μ / √2 (μ already scaled by `friction_safety`) it is exactly the project's 4-sided
  pyramid, whose edges are at μ from the normal at 45° between those axes;
- a contact's motion is a hard constraint with zero gains (J q̈ + J̇ v = 0, as ours);
- CoM, angular momentum, posture, base orientation and swing tasks with the project's gains and
  weights (the angular momentum weight divided by m²: TSID's rows are in N m s, ours per kg);
- the project's q̈ bounds (`JointLimits`, computed here) as TSID's `TaskJointBounds`.
TSID has no |q̈|² regularisation; its forces are regularised by `tsid_server.FORCE_REGULARIZATION`.
A tick TSID fails commands what ours command then: the braking fallback, its wrench split over the
contacts and its torques by inverse dynamics (`solved` False, TSID's status in `step`).
"""

from __future__ import annotations

import contextlib
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from mcwcm.exceptions import InvalidArgument, MissingDependency, SolverError
from mcwcm.robots.configuration import joint_rows

from ..control.acceleration_problem import contact_wrench, fallback_acceleration
from ..control.controller import FRICTION_SAFETY, Command, phase_terms, with_friction_safety
from ..control.force_distribution import ForceDistributor
from ..control.integral_action import IntegralAction
from ..control.limits import JointLimits
from ..control.motion_reference import MotionReference
from ..control.qp_step import QPStep
from ..control.tasks import TaskSettings
from ..control.torques import ContactPoints, inverse_dynamics
from ..solvers.qp_solver import QPSolution
from .tsid_environment import tsid_python
from .tsid_server import read_message, write_message

SERVER = Path(__file__).with_name("tsid_server.py")
#: TSID's model (the same URDF, read by Pinocchio 3.4) must weigh what ours does, to rounding.
MASS_TOL = 1e-9


class TSIDController:
    """TSID's inverse dynamics along a `MotionReference` (see the module docstring).

    Args:
        robot, reference, contact_sets, settings, dt, friction_safety: As `WholeBodyController`'s.
        python: The TSID environment's Python (default: `tsid_environment.tsid_python()`).

    Raises:
        MissingDependency: No TSID environment was found.
        InvalidArgument: The robot has no URDF to give TSID.
        InvalidArgument: A contact surface that is neither 2 nor 4 corners (TSID's `Contact6d`
            takes 4 points), or a pyramid not of 4 sides.
        SolverError: The server could not set the problem up (its error in the message), or its
            model is not ours (degrees of freedom or mass).
    """

    formulation = "tsid"

    def __init__(self, robot, reference: MotionReference, contact_sets, settings: TaskSettings | None = None,
                 dt: float = 1e-3, friction_safety: float = FRICTION_SAFETY, python: str | None = None) -> None:
        if robot.urdf is None:
            raise InvalidArgument(f"TSID builds the robot from its URDF, and robot {robot.name!r} has none (Robot.urdf)")
        python = python or tsid_python()
        if python is None:
            raise MissingDependency("no TSID environment: make one with `python controllers/peers/tsid_environment.py` "
                                    "(or set MCWCM_TSID_PYTHON to its python)")
        self.robot, self.reference, self.dt = robot, reference, dt
        self.settings = settings or TaskSettings()
        self.contact_sets = with_friction_safety(contact_sets, friction_safety)
        self.limits = JointLimits(robot)
        self.integral = IntegralAction(self.settings, dt) if any(self.settings.integral_gains) else None
        # for a tick TSID fails: the braking fallback's forces and torques, as our controllers make them
        self._distributors = [ForceDistributor(cs) for cs in self.contact_sets]
        self._points = [ContactPoints(cs) for cs in self.contact_sets]
        frames, phases, self._layout = self._setup(reference)
        s = self.settings
        tasks = {"com_gains": s.com_gains, "angular_momentum_gain": s.angular_momentum_gain, "posture_gains": s.posture_gains,
                 "base_gains": s.base_gains, "swing_gains": s.swing_gains, "contact_gains": s.contact_gains,
                 "weights": dict(s.weights), "mass": robot.mass}
        self._proc = subprocess.Popen([python, str(SERVER)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=sys.stderr)
        answer = self._call({"urdf": robot.urdf, "frames": frames, "phases": phases, "tasks": tasks, "dt": dt})
        if answer["nv"] != robot.nv or abs(answer["mass"] - robot.mass) > MASS_TOL * robot.mass:
            self.close()
            raise SolverError(f"TSID's model of {robot.urdf} has nv {answer['nv']} and {answer['mass']:.6g} kg, ours nv {robot.nv} "
                              f"and {robot.mass:.6g} kg", solver="tsid", status="model_mismatch")
        self.version = answer.get("tsid")
        self._phase = -1

    def _setup(self, reference: MotionReference):
        """The frames to add, each phase's contacts and swings in TSID's terms, and how to read forces back."""
        robot, model = self.robot, self.robot.model
        frames, phases, layout = [], [], []
        surfaces = {s for k in range(len(self.contact_sets)) for s in reference.contacts[k] + reference.swing_surfaces(k)}
        for s in sorted(surfaces):  # the surface frames themselves (the swing tasks track them)
            f = model.frames[robot.frame_id(s)]
            frames.append((s, model.names[f.parentJoint], f.placement.rotation.copy(), f.placement.translation.copy()))
        for k, cs in enumerate(self.contact_sets):
            q = reference.stances[k].q
            contacts, rows = [], []
            for s in reference.contacts[k]:
                idx = [i for i, c in enumerate(cs.contacts) if c.surface == s]
                if any(cs.contacts[i].sides != 4 for i in idx):
                    raise InvalidArgument(f"TSID's friction pyramid has 4 sides; surface {s!r} of phase {k} has other")
                if len(idx) not in (2, 4):
                    raise InvalidArgument(f"TSID's Contact6d takes 4 points; surface {s!r} of phase {k} has {len(idx)}")
                R_s, p_s = robot.frame_placement(q, s)
                Rc = cs.contacts[idx[0]].rotation  # columns t, b, n: the frame TSID's pyramid is square in
                f = model.frames[robot.frame_id(s)]
                name = f"{s} contact {k}"
                R_joint = f.placement.rotation @ (R_s.T @ Rc)
                frames.append((name, model.names[f.parentJoint], R_joint, f.placement.translation.copy()))
                points = np.array([Rc.T @ (cs.contacts[i].position - p_s) for i in idx])
                if len(idx) == 2:
                    points = np.vstack([points, points])
                mu = min(cs.contacts[i].mu for i in idx) / np.sqrt(2.0)
                contacts.append({"name": name, "frame": name, "points": points.T.copy(), "mu": float(mu)})
                rows.append((name, s, idx, R_s.T @ Rc))
            phases.append({"contacts": contacts, "swings": list(reference.swing_surfaces(k))})
            layout.append(rows)
        return frames, phases, layout

    def _call(self, message: dict) -> dict:
        try:
            write_message(self._proc.stdin, message)
            answer = read_message(self._proc.stdout)
        except BrokenPipeError:
            answer = None
        if answer is None:
            raise SolverError("the TSID server ended (see its error above)", solver="tsid", status="server_ended")
        if "error" in answer:
            raise SolverError(f"TSID: {answer['error']}", solver="tsid", status="error")
        return answer

    def close(self) -> None:
        """Stop the server."""
        if self._proc.poll() is None:
            self._proc.stdin.close()
            self._proc.wait(timeout=10)

    def __del__(self) -> None:  # pragma: no cover - best effort at interpreter exit
        with contextlib.suppress(Exception):
            self.close()

    def tick(self, t: float, q: np.ndarray, v: np.ndarray) -> Command:
        """TSID's command for the measured state (as `WholeBodyController.tick`, and raising as it does)."""
        k, terms = phase_terms(self.robot, self.reference, t, q, v, self._phase)
        self._phase = k
        t0 = time.perf_counter()
        ref = self.reference.at(t)
        if self.integral is not None:  # the same integral action as ours, on the targets TSID is given
            ref = self.integral(terms, ref)
        lo, hi = self.limits.acceleration_bounds(q, v, self.dt)
        shared_s = time.perf_counter() - t0  # the same work our tick does for these, counted for TSID too
        swings = {name: (fr.rotation, fr.position, fr.velocity, fr.acceleration) for name, fr in ref.swings.items()}
        answer = self._call({"t": t, "phase": k, "q": q, "v": v, "bounds": (lo, hi), "ref": {
            "com": (ref.com, ref.com_velocity, ref.com_acceleration), "angular_momentum_rate": ref.angular_momentum_rate,
            "posture": (ref.posture, ref.posture_velocity, ref.posture_acceleration),
            "base": (ref.base.rotation, ref.base.velocity, ref.base.acceleration), "swings": swings}})
        solved = answer["status"] == 0  # eiquadprog's HQP_STATUS_OPTIMAL
        status = "HQP_STATUS_OPTIMAL" if solved else f"HQP_STATUS_{answer['status']}"
        ts = answer["time_s"]
        timing = {"terms": shared_s + ts["problem"], "qp": ts["solve"], "forces": ts["readout"], "torques": 0.0}
        qdd = answer["qdd"] if solved else fallback_acceleration(terms, ref.contacts)
        wrench = contact_wrench(terms, qdd, self.robot.mass)
        if solved:
            tau, forces, how = answer["tau"], self._forces(k, terms, answer["forces"]), "qp"
        else:  # TSID's answer is not one: brake as our controllers do, with forces and torques to match
            split = self._distributors[k].distribute_checked(wrench, terms.com)
            forces, how = split.forces, split.status
            tau = joint_rows(inverse_dynamics(self.robot, terms, qdd, self._points[k], forces))
        step = QPStep(qdd, wrench, forces if solved else None, QPSolution(qdd, np.zeros(0), np.zeros(0), None, solved, status, 0),
                      tau if solved else None)
        return Command(tau, qdd, forces, wrench, step, how, k, ref, terms, timing)

    def _forces(self, k: int, terms, answer: dict) -> np.ndarray:
        """TSID's contact forces (per Contact6d, Shape (4, 3) on its frame's axes) as ours, Shape (n, 3), world frame."""
        forces = np.zeros((len(self.contact_sets[k].contacts), 3))
        for name, surface, idx, R_rel in self._layout[k]:
            local = answer[name]  # the contact frame moves with its link
            if len(idx) == 2:
                local = local[:2] + local[2:]
            forces[idx] = local @ (terms.placements[surface][0] @ R_rel).T
        return forces
