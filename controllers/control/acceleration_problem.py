"""The q̈ problem both whole-body QPs share: costs, contact equalities, bounds, wrench and fallback.

The tasks' weighted cost and strict rows, the contacts' equalities J q̈ + J̇ v = 0 and the joint
bounds (`cost_and_constraints`); the contact wrench a q̈ needs (`contact_wrench`); and what a
failed tick commands instead (`fallback_acceleration`).
"""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import BASE_NV
from mcwcm.wcm import GRAVITY

from ..solvers.problem import INFINITY
from .limits import JointLimits
from .motion_reference import FrameReference
from .tasks import Task
from .tasks.orientation_feedback import orientation_feedback
from .tasks.task_cost import TaskCost


def cost_and_constraints(tasks: tuple[Task, ...] | TaskCost, regularization: float, limits: JointLimits, terms, contacts, ref,
                         dt: float, contact_gains: tuple[float, float] = (0.0, 0.0)):
    """The parts both controllers share, for q̈ alone.

    Args:
        tasks: The QP's tasks (`TaskSettings.tasks`), summed in this order, or their `TaskCost`
            (made once by a controller: the tasks' split between the kernel and their rows).
        regularization: ε, the weight of |q̈|².
        limits: The joints' bounds.
        terms: This tick's `DynamicsTerms`.
        contacts: The surfaces held still.
        ref: The `Reference`.
        dt: The control period, seconds.
        contact_gains: (Kp, Kd) of the contacts' feedback (`contact_acceleration`).

    Returns:
        H Shape (nv, nv), g (nv,), A_eq (e, nv), b_eq (e,) (contacts first, then strict tasks),
        lower and upper bounds on q̈ (nv,) (the base unbounded).
    """
    nv = terms.v.shape[0]
    # held still: J q̈ + J̇ v = 0 (J: the contacts' Jacobians stacked), or toward their anchors
    J, drift = terms.rows_of(contacts)
    if any(contact_gains) and contacts:
        drift = drift - np.concatenate([contact_acceleration(terms, s, ref.anchors.get(s), contact_gains) for s in contacts])
    H, g, strict_A, strict_b = (tasks if isinstance(tasks, TaskCost) else TaskCost(tasks))(terms, ref, regularization)
    lower, upper = np.empty(nv), np.empty(nv)
    lower[:BASE_NV], upper[:BASE_NV] = -INFINITY, INFINITY  # the free-flyer: unbounded
    lower[BASE_NV:], upper[BASE_NV:] = limits.acceleration_bounds(terms.q, terms.v, dt)
    if strict_A:
        A_eq, b_eq = np.vstack([J, *strict_A]), np.concatenate([-drift, *strict_b])
    else:
        A_eq, b_eq = J, -drift
    return H, g, A_eq, b_eq, lower, upper


def contact_acceleration(terms, surface: str, anchor, gains: tuple[float, float]) -> np.ndarray:
    """What a contact surface's acceleration is held to, Shape (6,), [linear; angular], world axes.

    -Kp e - Kd J v: e is the surface's pose error from `anchor` (position p - p_a and rotation
    log₃(R R_aᵀ), both world axes, so that ė is its velocity J v): the swing task's PD toward a
    frame at rest (`orientation_feedback` for the turn). With a rigid contact e and J v stay zero
    and so does this. None as the anchor: no position feedback.
    """
    kp, kd = gains
    velocity = terms.jacobians[surface] @ terms.v
    if anchor is None:
        return -kd * velocity
    R, p = terms.placements[surface]
    still = FrameReference(anchor[0], anchor[1], np.zeros(6), np.zeros(6))
    return np.concatenate([-kp * (p - anchor[1]) - kd * velocity[:3], orientation_feedback(still, R, velocity[3:], gains)])


def contact_wrench(terms, qdd: np.ndarray, mass: float) -> np.ndarray:
    """[m c̈ - m g; L̇] about the CoM for q̈: ḣ = A_g q̈ + Ȧ_g v less gravity's share."""
    w = terms.centroidal_map @ qdd + terms.centroidal_drift
    w[:3] -= mass * np.asarray(GRAVITY)
    return w


#: The fallback brakes every joint with this damping, s⁻¹.
FALLBACK_DAMPING = 20.0


def fallback_acceleration(terms, contacts) -> np.ndarray:
    """What a tick commands when its QP fails: brake, q̈ = -K v as far as the contacts allow.

    The least-squares q̈ nearest -FALLBACK_DAMPING v with J_s q̈ + J̇_s v = 0 for the contacts
    (an equality-constrained least squares, solved by its KKT system): the robot keeps its
    contacts and comes to rest. It ignores the WCM: the caller sees `solved = False` and decides.
    """
    target = -FALLBACK_DAMPING * terms.v
    if not contacts:
        return target
    J, drift = terms.rows_of(contacts)
    r = -drift - J @ target
    if not (np.all(np.isfinite(J)) and np.all(np.isfinite(r))):  # a state gone bad: brake only
        return np.nan_to_num(target)
    # the nearest point of the affine set {J q̈ = -drift}: target + J⁺ r (J may be rank-deficient)
    return target + np.linalg.lstsq(J, r, rcond=None)[0]
