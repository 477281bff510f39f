"""Contact forces inside every friction pyramid that add up to a given wrench.

Given a contact set and a wrench w = [F; M] (moments about `point`), find α >= 0, one weight per
pyramid edge, with [Υ; Γ] α = w, minimising Σ_i |f_i|² + ε |α|² (f_i = U_i α_i, the force at
contact i): the least total squared force, which spreads the load over the contacts instead of
loading one and leaving others idle. ε (`EDGE_DAMPING`, relative) makes the problem strictly
convex when pyramid edges are parallel across contacts.

The equalities are taken on an orthonormal basis of the range of [Υ; Γ] (coplanar or collinear
contacts make it rank-deficient), so a w in the cone is always feasible; quadprog solves the QP
exactly (dual active set). If w lies outside the cone by more than rounding, or the QP reports
inconsistency, the nearest non-negative combination (NNLS) is returned with status ``"nearest"``
and its residual: the caller decides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import nnls

from mcwcm.contact_set import ContactSet
from mcwcm.exceptions import InvalidWrench
from mcwcm.validation import real_array

#: ε of the objective, relative to the force term.
EDGE_DAMPING = 1e-9
#: Singular values of [Υ; Γ] below this (relative) span nothing.
RANGE_RTOL = 1e-10
#: The answer's residual |[Υ; Γ] α - w| accepted as exact, relative to 1 + |w|.
RESIDUAL_TOL = 1e-9


@dataclass(frozen=True)
class ForceDistribution:
    """Contact forces for one wrench.

    Attributes:
        forces: Shape (n, 3), world frame, newtons: the force at each contact, in its order.
        alpha: Shape (N,): the weight of each pyramid edge (>= 0).
        status: ``"ok"`` (the wrench is met to RESIDUAL_TOL) or ``"nearest"`` (it is not in the
            cone: the forces give the nearest wrench the contacts can make).
        residual: |[Υ; Γ] α - w|, newtons and newton metres.
    """

    forces: np.ndarray
    alpha: np.ndarray
    status: str
    residual: float


def distribute(contact_set: ContactSet, wrench, point) -> ForceDistribution:
    """Distribute `wrench` (Shape (6,), [F; M] with M about `point`) over the contacts."""
    import quadprog

    w = real_array(wrench, (6,), "wrench", InvalidWrench)
    G = contact_set.wrench_generators(real_array(point, (3,), "point", InvalidWrench))
    U = contact_set.force_generators()
    owner = contact_set.generator_owner
    N = G.shape[1]
    # Σ_i |f_i|² = αᵀ H α with H block-diagonal per contact: U_iᵀ U_i
    H = np.zeros((N, N))
    for i in range(len(contact_set)):
        idx = np.flatnonzero(owner == i)
        H[np.ix_(idx, idx)] = U[:, idx].T @ U[:, idx]
    H += EDGE_DAMPING * np.trace(H) / N * np.eye(N)
    Uq, s, _ = np.linalg.svd(G, full_matrices=False)
    Q = Uq[:, s > RANGE_RTOL * s[0]]  # Shape (6, r): the range of G
    A_eq, b_eq = Q.T @ G, Q.T @ w
    alpha = None
    if np.linalg.norm(w - Q @ b_eq) <= RESIDUAL_TOL * (1.0 + np.linalg.norm(w)):  # w in the range
        try:
            alpha = quadprog.solve_qp(H, np.zeros(N), np.hstack([A_eq.T, np.eye(N)]), np.concatenate([b_eq, np.zeros(N)]),
                                      A_eq.shape[0])[0]
        except ValueError:  # "constraints are inconsistent": w is outside the cone
            alpha = None
    if alpha is not None:
        alpha = np.maximum(alpha, 0.0)
        residual = float(np.linalg.norm(G @ alpha - w))
        if residual <= RESIDUAL_TOL * (1.0 + np.linalg.norm(w)):
            return ForceDistribution(_forces(U, owner, alpha, len(contact_set)), alpha, "ok", residual)
    scale = np.linalg.norm(G, axis=0)
    beta, _ = nnls(G / scale, w)
    alpha = beta / scale
    residual = float(np.linalg.norm(G @ alpha - w))
    status = "ok" if residual <= RESIDUAL_TOL * (1.0 + np.linalg.norm(w)) else "nearest"
    return ForceDistribution(_forces(U, owner, alpha, len(contact_set)), alpha, status, residual)


def _forces(U: np.ndarray, owner: np.ndarray, alpha: np.ndarray, n: int) -> np.ndarray:
    return np.stack([U[:, owner == i] @ alpha[owner == i] for i in range(n)])
