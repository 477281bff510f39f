"""One control tick: Pinocchio terms, the whole-body QP, contact forces, joint torques.

Two contact models (`planning.contact_model`), the same tasks:
- `WCMRows` (the paper's): `WholeBodyQP` chooses q̈ under the shifted WCM; `ForceDistributor`
  then splits the wrench it needs over the contacts (least total squared force), and inverse
  dynamics gives the torques;
- `ForceVariables` (the baseline, TSID-style): `ForceQP` chooses q̈ and the forces together, and
  with ``torque_limits=True`` keeps every torque within the URDF's effort limits.

The QP of each model is `model_qp.whole_body_qp`'s (registered per model class).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from mcwcm.contact_set import ContactSet
from mcwcm.exceptions import InvalidArgument, InvalidConfiguration
from mcwcm.robots.configuration import joint_rows

from ..planning.contact_model import WCM_ROWS, ContactModel
from ..planning.receding_horizon import MPCOptions, mpc_for
from .dynamics_terms import DynamicsTerms, all_finite, dynamics_terms
from .force_distribution import ForceDistributor
from .integral_action import IntegralAction
from .model_qp import whole_body_qp
from .motion_reference import MotionReference, Reference
from .qp_step import QPStep, WholeBodyQPSolver
from .tasks import TaskSettings
from .torques import ContactPoints, inverse_dynamics


@dataclass(frozen=True, eq=False)
class Command:
    """What one tick commands, and why.

    Attributes:
        tau: Shape (nv - 6,): joint torques, N m (None from a controller made with
            ``WCMRows(torques=False)``).
        qdd: Shape (nv,): the accelerations the QP chose.
        forces: Shape (n, 3), world frame, N: the contact forces at the phase's contacts (None
            where `tau` is).
        wrench: Shape (6,): the contact wrench q̈ needs, about the CoM.
        step: The QP's `QPStep` (its status, iterations and KKT residuals).
        distribution: ``"ok"``, ``"nearest"`` (the wrench was outside the cone), ``"qp"`` (the
            forces came from the force-variable QP) or ``"skipped"`` (no torques asked for).
        phase: The phase index.
        reference: The `Reference` the QP tracked (with an MPC, its re-plan's CoM).
        terms: The `DynamicsTerms` at the measured state.
        timing: Seconds spent on ``terms``, ``qp``, ``forces`` and ``torques``; and, of ``qp``, on
            what its QP times itself (`WholeBodyQP.timing`: ``cost``, ``null_space``).
        tracked: The motion's own `Reference` at this time, before an MPC re-planned it (None:
            `reference` is it). How far the robot is from its motion is measured against this:
            a re-plan starts from the measured CoM, so the error against it is always small.
    """

    tau: np.ndarray | None
    qdd: np.ndarray
    forces: np.ndarray | None
    wrench: np.ndarray
    step: QPStep
    distribution: str
    phase: int
    reference: Reference
    terms: DynamicsTerms
    timing: dict
    tracked: Reference | None = None

    @property
    def plan_reference(self) -> Reference:
        """The motion's own `Reference` (`tracked`, or `reference` without an MPC)."""
        return self.reference if self.tracked is None else self.tracked

    @property
    def solved(self) -> bool:
        """The QP was solved (False: `qdd` is the fallback, see `whole_body_qp`)."""
        return self.step.solved

    @property
    def status(self) -> str:
        """The QP's status name (`QPStep.status`)."""
        return self.step.status

    @property
    def softened(self) -> float:
        """0, or how far (rad s⁻²) the answer left a joint's bound on q̈ (`QPStep.softened`)."""
        return self.step.softened


#: The controller works with every μ times this: forces it chooses keep a tenth of their friction
#: in reserve, so that what the simulated (or real) contacts do differently from the model does
#: not make them slip. The simulation checks the forces against the true μ.
FRICTION_SAFETY = 0.9


def with_friction_safety(contact_sets, friction_safety: float) -> list[ContactSet]:
    """Per phase, its contacts with μ scaled by `friction_safety` (what a controller works with).

    Raises:
        InvalidArgument: `friction_safety` not in (0, 1].
    """
    if not 0.0 < friction_safety <= 1.0:
        raise InvalidArgument(f"friction_safety must be in (0, 1], got {friction_safety!r}")
    return [ContactSet(dataclasses.replace(c, mu=c.mu * friction_safety) for c in cs) for cs in contact_sets]


def phase_terms(robot, reference: MotionReference, t: float, q: np.ndarray, v: np.ndarray, started: int):
    """A tick's start, shared by every controller: check the state, compute its terms, enter a new phase.

    Args:
        robot: The robot.
        reference: The motion tracked.
        t: Seconds.
        q: Shape (nq,), the measured configuration.
        v: Shape (nv,), the measured velocity.
        started: The phase last started (`reference.start_phase` runs when t is in another).

    Returns:
        (the phase at t, the `DynamicsTerms` at (q, v) for its contacts and swinging surfaces).

    Raises:
        InvalidConfiguration: q or v has the wrong shape or is not finite (a bad state gets an
            error, not a command computed from NaN).
    """
    finite = all_finite(q, v) if q.dtype == v.dtype == np.float64 else bool(np.isfinite(q).all() and np.isfinite(v).all())
    if q.shape != (robot.nq,) or v.shape != (robot.nv,) or not finite:
        raise InvalidConfiguration(f"q and v must be finite arrays of shape ({robot.nq},) and ({robot.nv},), "
                                   f"got shapes {q.shape}, {v.shape}" + ("" if finite else " with non-finite entries"))
    k = reference.phase_at(t)
    terms = dynamics_terms(robot, q, v, reference.tick_frames(k))
    if k != started:
        reference.start_phase(k, terms.placements)
    return k, terms


class WholeBodyController:
    """The whole-body controller along a `MotionReference`.

    Args:
        robot: The robot.
        reference: The motion to track.
        contact_sets: Per phase, its `ContactSet` (each contact knows its `surface`), true μ.
        contact_model: `WCMRows` (``torques=False``: skip the force distribution and inverse
            dynamics, for a caller that wants q̈ and the certified wrench only; its commands have
            no τ) or `ForceVariables` (``torque_limits=True``: keep torques within the effort
            limits).
        settings: Task gains, weights and priorities.
        dt: Control period, seconds.
        friction_safety: In (0, 1]: the share of μ the controller uses (`FRICTION_SAFETY`).
        mpc: None: track the reference's CoM; `MPCOptions`: re-plan it with the receding-horizon
            planner of its contact model and settings (`mpc_reference.MPCFeed`). Its rows are
            this controller's (μ × `friction_safety`, each phase's WCM about its stance's CoM),
            so that what the MPC plans the whole-body QP can make.

    Attributes:
        torques: The ticks compute joint torques (`ContactModel.torques`).
        mpc: The `MPCFeed`, or None.
        integral: The `IntegralAction` (`TaskSettings.integral_gains` not both zero), or None.
        contact_sets: Per phase, the contacts with μ scaled by `friction_safety`.
        wcms: Per phase, their WCM (about the phase's stance CoM), computed once here.
    """

    def __init__(self, robot, reference: MotionReference, contact_sets, contact_model: ContactModel = WCM_ROWS,
                 settings: TaskSettings | None = None, dt: float = 1e-3, friction_safety: float = FRICTION_SAFETY,
                 mpc: MPCOptions | None = None) -> None:
        if mpc is not None and not isinstance(mpc, MPCOptions):
            raise InvalidArgument(f"mpc must be None or MPCOptions(...), got {mpc!r}")
        self.robot, self.reference, self.contact_model = robot, reference, contact_model
        self.contact_sets = with_friction_safety(contact_sets, friction_safety)
        self.wcms = [cs.wcm(st.com) for cs, st in zip(self.contact_sets, reference.stances, strict=True)]
        self.settings = settings or TaskSettings()
        self.qp: WholeBodyQPSolver = whole_body_qp(contact_model, robot, self.wcms, self.contact_sets, self.settings, dt)
        self.torques = contact_model.torques
        # the WCM controller's forces, and either's when its QP fails and the fallback needs them
        self._distributors = [ForceDistributor(cs) for cs in self.contact_sets]
        self._points = [ContactPoints(cs) for cs in self.contact_sets]
        self._phase = -1
        self.mpc = None if mpc is None else self._mpc(mpc)
        self.integral = IntegralAction(self.settings, dt) if any(self.settings.integral_gains) else None

    def _mpc(self, options: MPCOptions):
        from .mpc_reference import MPCFeed

        return MPCFeed(mpc_for(self.reference.plan, self.robot.mass, self.wcms, self.contact_sets, options.contact_model,
                               options.settings, target=self.reference.com_state))

    def tick(self, t: float, q: np.ndarray, v: np.ndarray) -> Command:
        """The command for the measured state (q Shape (nq,), v Shape (nv,)) at time t.

        Raises:
            InvalidConfiguration: q or v has the wrong shape or is not finite (a bad state gets an
                error, not a command computed from NaN).
        """
        t0 = time.perf_counter()
        k, terms = phase_terms(self.robot, self.reference, t, q, v, self._phase)
        self._phase = k
        ref = self.reference.at(t)
        tracked = ref
        if self.mpc is not None:
            ref = self.mpc(t, terms, ref)
        if self.integral is not None:  # on the tracked reference's errors, which a re-plan does not hide
            ref = self.integral(terms, ref, tracked)
        t1 = time.perf_counter()
        step = self.qp.solve(terms, ref)
        t2 = time.perf_counter()
        if step.forces is not None:
            forces, how, tau, t3 = step.forces, "qp", step.torques, t2
        elif not self.torques:
            forces, how, tau, t3 = None, "skipped", None, t2
        else:
            split = self._distributors[k].distribute_checked(step.wrench, terms.com)
            forces, how = split.forces, split.status
            t3 = time.perf_counter()
            tau = joint_rows(inverse_dynamics(self.robot, terms, step.qdd, self._points[k], forces))
        t4 = time.perf_counter() if tau is not None else t3
        timing = {"terms": t1 - t0, "qp": t2 - t1, "forces": t3 - t2, "torques": t4 - t3}
        timing.update(getattr(self.qp, "timing", ()))  # the QP's own parts of its time, where it keeps them
        return Command(tau, step.qdd, forces, step.wrench, step, how, k, ref, terms, timing, None if self.mpc is None else tracked)

