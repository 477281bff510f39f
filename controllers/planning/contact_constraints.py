"""The contact constraints of a CoM plan at one phase's points, evaluated on numbers.

The WCM formulation (the paper's): the phase's W, computed once about a reference point r, shifted
to the CoM c by eq. 14, W_Δ [F; L̇] = W_F F + W_M (Δ × F + L̇) >= 0 with Δ = c - r and
F = m (c̈ - g): bilinear in c and c̈. The NLP (`trajectory_nlp`) imposes these rows symbolically;
this module evaluates them at a plan, which the lazy-row check, the margins and the failure
diagnosis read. The baseline formulation (contact forces, one α >= 0 per generator with
Newton-Euler as equalities) is built in `trajectory_nlp` too.
"""

from __future__ import annotations

import numpy as np


def wcm_rows_numeric(W: np.ndarray, reference: np.ndarray, c, F, Ld) -> np.ndarray:
    """Every row of W shifted to each point's CoM, at n points, Shape (k, n), newtons.

    Args:
        W: Shape (k, 6): the phase's WCM about `reference`.
        reference: Shape (3,), world frame.
        c: Shape (3, n): the CoM at each point.
        F: Shape (3, n): m (c̈ - g) there.
        Ld: Shape (3, n) or None: L̇ there (None: zero).
    """
    moment = np.cross(c - np.asarray(reference)[:, None], F, axis=0) + (0.0 if Ld is None else Ld)
    return W[:, :3] @ F + W[:, 3:] @ moment
