"""The q̈ problem both whole-body QPs share: costs, contact equalities, bounds, wrench and fallback.

The tasks' weighted cost and strict rows, the contacts' equalities J q̈ + J̇ v = 0 and the joint
bounds (`cost_and_constraints`); the contact wrench a q̈ needs (`contact_wrench`); and what a
failed tick commands instead (`fallback_acceleration`).
"""

from __future__ import annotations

import numpy as np

from mcwcm.wcm import GRAVITY

from ..solvers.qp_solver import INFINITY
from .limits import JointLimits
from .motion_reference import FrameReference
from .tasks import Task
from .tasks.orientation_feedback import orientation_feedback


def cost_and_constraints(tasks: tuple[Task, ...], regularization: float, limits: JointLimits, terms, contacts, ref,
                         dt: float, contact_gains: tuple[float, float] = (0.0, 0.0)):
    """The parts both controllers share, for q̈ alone.

    Args:
        tasks: The QP's tasks (`TaskSettings.tasks`), summed in this order.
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
    H = np.zeros((nv, nv))
    diagonal = H.reshape(-1)[:: nv + 1]  # a view of H's diagonal
    diagonal += regularization
    g = np.zeros(nv)
    eq_A = [terms.jacobians[s] for s in contacts]
    if any(contact_gains):
        eq_b = [contact_acceleration(terms, s, ref.anchors.get(s), contact_gains) - terms.drifts[s] for s in contacts]
    else:  # held still: J q̈ + J̇ v = 0
        eq_b = [-terms.drifts[s] for s in contacts]
    dense_A, dense_b = [], []  # tasks on all of q̈, scaled by √weight: one product for all
    for task in tasks:
        w = task.weight
        for block in task.rows(terms, ref):
            c = block.cols
            if task.strict:
                eq_A.append(block.matrix(nv))
                eq_b.append(block.b)
            elif block.A is None:  # the identity on its columns
                diagonal[c] += w
                g[c] -= w * block.b
            elif c.start == 0 and c.stop == nv:
                dense_A.append(np.sqrt(w) * block.A)
                dense_b.append(np.sqrt(w) * block.b)
            else:
                H[c, c] += w * (block.A.T @ block.A)
                g[c] -= w * (block.A.T @ block.b)
    if dense_A:
        D, d = np.vstack(dense_A), np.concatenate(dense_b)
        H += D.T @ D
        g -= D.T @ d
    lo, hi = limits.acceleration_bounds(terms.q, terms.v, dt)
    lower = np.concatenate([np.full(6, -INFINITY), lo])
    upper = np.concatenate([np.full(6, INFINITY), hi])
    A_eq = np.vstack(eq_A) if eq_A else np.zeros((0, nv))
    b_eq = np.concatenate(eq_b) if eq_b else np.zeros(0)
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
    J = np.vstack([terms.jacobians[s] for s in contacts])
    r = -np.concatenate([terms.drifts[s] for s in contacts]) - J @ target
    if not (np.all(np.isfinite(J)) and np.all(np.isfinite(r))):  # a state gone bad: brake only
        return np.nan_to_num(target)
    # the nearest point of the affine set {J q̈ = -drift}: target + J⁺ r (J may be rank-deficient)
    return target + np.linalg.lstsq(J, r, rcond=None)[0]
