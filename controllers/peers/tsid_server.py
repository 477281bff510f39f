"""TSID's side of the peer controller: runs in TSID's own environment, one tick per request.

This file is run as a script by the TSID environment's Python (`tsid_environment`): TSID 1.7.1's
wheels are built against Pinocchio 3.4, which cannot share an environment with the project's
Pinocchio 4. It imports numpy, pinocchio and tsid only, never mcwcm. `tsid_controller` starts it
and talks to it over stdin/stdout: each message is a pickled dict, preceded by its length (8
bytes, little-endian).

The first message sets up the problem; every later one is a tick:

- setup: ``{"urdf", "frames", "phases", "tasks", "dt"}``, answered with ``{"ready", "tsid" (its
  version), "nv", "mass"}`` so that the client can check the model is its own. `frames`: the contact
  frames to add, ``(name, parent joint, R, p)`` each (placement in the joint, so that each frame's
  z is its contact normal and its x the contacts' tangent). `phases`: per phase, ``{"contacts":
  [{"name", "frame", "points" (3, 4) in the frame, "mu"}], "swings": [frame names]}``. `tasks`:
  gains and weights (see `_Problem`).
- tick: ``{"t", "phase", "q", "v", "ref", "bounds"}``; the answer ``{"qdd", "tau", "forces",
  "status", "time_s"}`` or ``{"error"}``.

The TSID problem is the project's force-variable QP written in TSID's terms: the same tasks and
gains (CoM, angular momentum, posture, base orientation, swings) as weighted costs, each contact
surface a `Contact6d` held still as a hard constraint with its friction pyramid, and the q̈
bounds the project's controller computes, as `TaskJointBounds`.
"""

from __future__ import annotations

import pickle
import struct
import sys
import time

import numpy as np

#: The contact forces' regularisation weight in TSID's cost, per N²: TSID's Contact6d regularises
#: the forces themselves (not in units of the weight), so this is the project's 1e-3 per unit of
#: weight² divided by (m g)² for Talos (about 9e5 N²), rounded.
FORCE_REGULARIZATION = 1e-9
#: The largest normal force a contact point may carry, N: no bound in practice (Talos weighs 886 N).
MAX_NORMAL_FORCE = 1e6
#: TaskJointBounds' velocity bounds, rad s⁻¹: none (the acceleration bounds already hold them).
NO_VELOCITY_BOUND = 1e10


def read_message(stream):
    """The next message on a binary stream (a pickled object after its 8-byte length), or None at its end."""
    header = stream.read(8)
    if len(header) < 8:
        return None
    (size,) = struct.unpack("<Q", header)
    return pickle.loads(stream.read(size))


def write_message(stream, message) -> None:
    """Send `message` on a binary stream, framed as `read_message` reads it."""
    body = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(struct.pack("<Q", len(body)) + body)
    stream.flush()


class _Problem:
    """TSID's formulation of one scenario, its contacts switched per phase."""

    def __init__(self, setup: dict) -> None:
        import pinocchio as pin
        import tsid.tsid_pywrap as tsid

        self.pin, self.tsid = pin, tsid
        model = pin.buildModelFromUrdf(setup["urdf"], pin.JointModelFreeFlyer())
        for name, joint, R, p in setup["frames"]:
            jid = model.getJointId(joint)
            model.addFrame(pin.Frame(name, jid, model.getFrameId(joint), pin.SE3(np.asarray(R), np.asarray(p)),
                                     pin.FrameType.OP_FRAME))
        self.robot = tsid.RobotWrapper(model, tsid.FLOATING_BASE_SYSTEM, False)
        self.model = model
        self.formulation = tsid.InverseDynamicsFormulationAccForce("tsid", self.robot, False)
        nv, tasks = model.nv, setup["tasks"]
        q0 = pin.neutral(model)
        self.formulation.computeProblemData(0.0, q0, np.zeros(nv))
        self.phases = setup["phases"]
        self.com = tsid.TaskComEquality("com", self.robot)
        self.com.setKp(tasks["com_gains"][0] * np.ones(3))
        self.com.setKd(tasks["com_gains"][1] * np.ones(3))
        self.am = tsid.TaskAMEquality("angular_momentum", self.robot)
        self.am.setKp(tasks["angular_momentum_gain"] * np.ones(3))
        self.am.setKd(np.zeros(3))
        self.posture = tsid.TaskJointPosture("posture", self.robot)
        self.posture.setKp(tasks["posture_gains"][0] * np.ones(nv - 6))
        self.posture.setKd(tasks["posture_gains"][1] * np.ones(nv - 6))
        self.base = tsid.TaskSE3Equality("base", self.robot, "root_joint")
        self.base.setKp(tasks["base_gains"][0] * np.ones(6))
        self.base.setKd(tasks["base_gains"][1] * np.ones(6))
        self.base.setMask(np.array([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]))
        self.base.useLocalFrame(False)
        self.bounds = tsid.TaskJointBounds("joint_bounds", self.robot, setup["dt"])
        self.bounds.setVelocityBounds(-NO_VELOCITY_BOUND * np.ones(nv - 6), NO_VELOCITY_BOUND * np.ones(nv - 6))
        w = tasks["weights"]
        # the project's rows are in m s⁻² (CoM) and m² s⁻² (angular momentum / m): TSID's in m s⁻²
        # and N m s, so the angular momentum weight is divided by m²
        self.formulation.addMotionTask(self.com, w["com"], 1, 0.0)
        self.formulation.addMotionTask(self.am, w["angular_momentum"] / tasks["mass"] ** 2, 1, 0.0)
        self.formulation.addMotionTask(self.posture, w["posture"], 1, 0.0)
        self.formulation.addMotionTask(self.base, w["base"], 1, 0.0)
        self.formulation.addMotionTask(self.bounds, 1.0, 0, 0.0)
        self.swing_gains, self.swing_weight = tasks["swing_gains"], w["swing"]
        self.contact_gains = tasks["contact_gains"]
        self.contacts: dict = {}
        self.swings: dict = {}
        self.phase = -1
        self.solver = tsid.SolverHQuadProgFast("hqp")

    def _enter(self, k: int, q, v) -> None:
        """Switch the contacts and swing tasks to phase k's (held where they are now)."""
        tsid, f = self.tsid, self.formulation
        f.computeProblemData(0.0, q, v)
        data = f.data()
        for name in list(self.contacts):
            f.removeRigidContact(name, 0.0)
        for name in list(self.swings):
            f.removeTask(name, 0.0)
        self.contacts, self.swings = {}, {}
        for c in self.phases[k]["contacts"]:
            contact = tsid.Contact6d(c["name"], self.robot, c["frame"], np.asarray(c["points"]), np.array([0.0, 0.0, 1.0]),
                                     c["mu"], 0.0, MAX_NORMAL_FORCE)
            contact.setKp(self.contact_gains[0] * np.ones(6))  # held to where it is now, as ours
            contact.setKd(self.contact_gains[1] * np.ones(6))
            contact.setReference(self.robot.framePosition(data, self.model.getFrameId(c["frame"])))
            f.addRigidContact(contact, FORCE_REGULARIZATION)  # its motion a hard constraint
            self.contacts[c["name"]] = contact
        for frame in self.phases[k]["swings"]:
            task = tsid.TaskSE3Equality("swing " + frame, self.robot, frame)
            task.setKp(self.swing_gains[0] * np.ones(6))
            task.setKd(self.swing_gains[1] * np.ones(6))
            task.useLocalFrame(False)
            f.addMotionTask(task, self.swing_weight, 1, 0.0)
            self.swings["swing " + frame] = task
        self.solver.resize(f.nVar, f.nEq, f.nIn)
        self.phase = k

    def tick(self, msg: dict) -> dict:
        tsid, pin = self.tsid, self.pin
        q, v, ref = np.asarray(msg["q"]), np.asarray(msg["v"]), msg["ref"]
        if msg["phase"] != self.phase:
            self._enter(msg["phase"], q, v)
        t0 = time.perf_counter()
        self.com.setReference(_sample(tsid, 3, ref["com"]))
        am = tsid.TrajectorySample(3)
        am.derivative(np.asarray(ref["angular_momentum_rate"]))
        self.am.setReference(am)
        self.posture.setReference(_sample(tsid, len(ref["posture"][0]), ref["posture"]))
        self.base.setReference(_se3_sample(tsid, pin, *ref["base"]))
        for frame, (R, p, vel, acc) in ref["swings"].items():
            self.swings["swing " + frame].setReference(_se3_sample(tsid, pin, R, vel, acc, p))
        self.bounds.setAccelerationBounds(np.asarray(msg["bounds"][0]), np.asarray(msg["bounds"][1]))
        problem = self.formulation.computeProblemData(msg["t"], q, v)
        t1 = time.perf_counter()
        sol = self.solver.solve(problem)
        t2 = time.perf_counter()
        qdd = np.array(self.formulation.getAccelerations(sol))
        tau = np.array(self.formulation.getActuatorForces(sol))
        forces = {name: np.array(self.formulation.getContactForce(name, sol)).reshape(4, 3) for name in self.contacts}
        t3 = time.perf_counter()
        return {"qdd": qdd, "tau": tau, "forces": forces, "status": int(sol.status),
                "time_s": {"problem": t1 - t0, "solve": t2 - t1, "readout": t3 - t2}}


def _sample(tsid, n: int, pva):
    """A TSID trajectory sample of size n: value, first and second derivative."""
    s = tsid.TrajectorySample(n)
    s.value(np.asarray(pva[0]))
    s.derivative(np.asarray(pva[1]))
    s.second_derivative(np.asarray(pva[2]))
    return s


def _se3_sample(tsid, pin, R, velocity, acceleration, p=None):
    """A TSID SE3 sample: the pose (R, p), its twist and its acceleration (6 each, world axes)."""
    s = tsid.TrajectorySample(12, 6)
    s.value(pin.SE3(np.asarray(R), np.zeros(3) if p is None else np.asarray(p)))
    s.derivative(np.asarray(velocity))
    s.second_derivative(np.asarray(acceleration))
    return s


def main() -> None:
    """Serve: set up from the first message, then answer each tick until stdin closes."""
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # nothing but messages on the pipe
    problem = None
    while (msg := read_message(stdin)) is not None:
        try:
            if problem is None:
                problem = _Problem(msg)
                from importlib.metadata import version

                write_message(stdout, {"ready": True, "tsid": version("tsid"), "nv": problem.model.nv,
                                "mass": float(sum(i.mass for i in problem.model.inertias))})
            else:
                write_message(stdout, problem.tick(msg))
        except Exception as exc:  # the client raises it, named; the server keeps serving
            write_message(stdout, {"error": f"{type(exc).__name__}: {exc}"})


if __name__ == "__main__":
    main()
