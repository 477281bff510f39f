"""Ground truth, by an LP: is a wrench a non-negative combination of the wrench generators?"""

from __future__ import annotations

import numpy as np

from .contact_set import ContactSet
from .exceptions import InvalidWrench
from .lp import residual_to_cone
from .tolerances import LP_FEASIBILITY_TOL
from .validation import real_array


def wrench_feasible_lp(contact_set: ContactSet, wrench, point, tol: float = LP_FEASIBILITY_TOL) -> bool:
    """True when some alpha >= 0 has [Upsilon; Gamma] alpha = wrench, decided by an LP (HiGHS).

    Independent of the WCM: it works on the generators directly, so it is the reference the WCM is
    tested against. About 2 ms a call; not for loops.

    Args:
        contact_set: The contacts.
        wrench: Shape (6,), [F; M] with M about `point`, world frame.
        point: Shape (3,), world frame, metres.
        tol: Allowed 1-norm residual relative to 1 + |wrench|.
    """
    w = real_array(wrench, (6,), "wrench", InvalidWrench)
    return wrench_residual_lp(contact_set, w, point) <= tol * (1.0 + float(np.linalg.norm(w)))


def wrench_residual_lp(contact_set: ContactSet, wrench, point) -> float:
    """Min |[Upsilon; Gamma] alpha - wrench|_1 over alpha >= 0 (0 for feasible wrenches)."""
    w = real_array(wrench, (6,), "wrench", InvalidWrench)
    G = contact_set.wrench_generators(point)
    scale = np.linalg.norm(G, axis=0)
    return residual_to_cone(G / scale, w)
