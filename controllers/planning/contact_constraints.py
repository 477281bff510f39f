"""The contact constraints of a CoM plan at one phase's knots, in the two formulations compared.

- **WCM** (the paper's): the phase's W, computed once about a reference point r, shifted to the
  knot's CoM by eq. 14: W_Δ [F; L̇] = W_F F + W_M (Δ × F + L̇) >= 0 with Δ = c - r and
  F = m (c̈ - g). One block of k rows per knot, bilinear in c and c̈.
- **Contact forces** (the baseline): one α >= 0 per generator per knot with Newton-Euler as
  equalities, Υ α = F and Γ₀ α = L̇ + c × F (Γ₀: moments about the world origin).

Rows are scaled by 1 / (m |g|), so a row value is in units of the robot's weight.
"""

from __future__ import annotations

import numpy as np


def wcm_rows(ca, W: np.ndarray, reference: np.ndarray, C, F, Ld, weight: float):
    """The WCM rows at a phase's knots, Shape (k, n): each column one knot's W_Δ [F; L̇] / weight.

    (Writing y = [F; Δ × F + L̇] as an auxiliary variable, so that the k rows are linear in it,
    was tried: no faster, IPOPT's time goes into the k inequalities themselves.)

    Args:
        ca: The casadi module.
        W: Shape (k, 6): the phase's WCM about `reference` (k > 0).
        reference: Shape (3,), world frame: where W was computed.
        C: Shape (3, n): the knots' CoM (casadi).
        F: Shape (3, n): m (c̈ - g) at the knots (casadi).
        Ld: Shape (3, n) or None: L̇ at the knots (None: zero).
        weight: m |g|, newtons.
    """
    delta = C - ca.repmat(ca.DM(reference), 1, C.shape[1])
    moment = ca.cross(delta, F, 1)
    if Ld is not None:
        moment = moment + Ld
    return (ca.mtimes(ca.DM(W[:, :3]), F) + ca.mtimes(ca.DM(W[:, 3:]), moment)) / weight


def wcm_rows_numeric(W: np.ndarray, reference: np.ndarray, c, F, Ld) -> np.ndarray:
    """`wcm_rows` on numbers (unscaled): Shape (k, n)."""
    moment = np.cross(c - np.asarray(reference)[:, None], F, axis=0) + (0.0 if Ld is None else Ld)
    return W[:, :3] @ F + W[:, 3:] @ moment


def force_balance(ca, opti, contact_set, C, F, Ld, weight: float):
    """Newton-Euler with one α >= 0 per generator per knot; returns the α variables (N, n)."""
    U = contact_set.force_generators()
    G0 = contact_set.wrench_generators(np.zeros(3))[3:]  # moments about the world origin
    n = C.shape[1]
    alpha = opti.variable(U.shape[1], n)  # in units of the robot's weight
    opti.subject_to(ca.vec(alpha) >= 0)
    opti.subject_to(ca.vec(ca.mtimes(ca.DM(U), alpha) - F / weight) == 0)
    moment = ca.cross(C, F, 1) if Ld is None else Ld + ca.cross(C, F, 1)
    opti.subject_to(ca.vec(ca.mtimes(ca.DM(G0), alpha) - moment / weight) == 0)
    opti.set_initial(alpha, 1.0 / U.shape[1])
    return alpha
