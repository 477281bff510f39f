"""Ground truth, by an LP: is a wrench a non-negative combination of the wrench generators?

The LP is posed where it is well conditioned, whatever point the question is asked about: the
wrench is moved to the contacts' centroid c (M_c = M_p + (p - c) x F), moments are divided by
the contacts' extent L so that forces and moments are numbers of the same size, generators and
wrench are scaled to unit norm, and the residual is then compared with an absolute tolerance.
A cone is unchanged by all three steps, so the answer is the answer at `point`.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .contact_set import ContactSet
from .contacts import Contact
from .exceptions import InvalidContact, InvalidWrench
from .limits import MAX_COORDINATE
from .lp import residual_to_cone
from .tolerances import LP_FEASIBILITY_TOL
from .validation import coordinates, real_array, tolerance


def wrench_feasible_lp(contact_set: ContactSet | Iterable[Contact], wrench, point, tol: float = LP_FEASIBILITY_TOL) -> bool:
    """True when some alpha >= 0 has [Upsilon; Gamma] alpha = wrench, decided by an LP (HiGHS).

    Independent of the WCM: it works on the generators directly, so it is the reference the WCM is
    tested against. About 2 ms a call; not for loops.

    Args:
        contact_set: The contacts (a ContactSet, or Contacts to make one of).
        wrench: Shape (6,), [F; M] with M about `point`, world frame.
        point: Shape (3,), world frame, metres, within ±MAX_COORDINATE.
        tol: Allowed 1-norm residual of the unit-norm scaled wrench (see `wrench_relative_residual_lp`).
    """
    t = tolerance(tol, "tol", InvalidWrench)
    return wrench_relative_residual_lp(contact_set, wrench, point) <= t


def wrench_relative_residual_lp(contact_set: ContactSet | Iterable[Contact], wrench, point) -> float:
    """The scale-free distance of a wrench from the contact wrench cone (0 when feasible).

    Min |G_hat alpha - w_hat|_1 over alpha >= 0, where w_hat is the wrench with moments about the
    contacts' centroid, moments divided by the contacts' extent L (1 m for a single point), scaled
    to unit norm, and G_hat the generators treated alike with unit columns. It is at most 2 (the
    residual of alpha = 0 is |w_hat|_1 <= sqrt(6)), independent of the wrench's size and of how far
    `point` is from the contacts.
    """
    cs = _as_contact_set(contact_set)
    w = real_array(wrench, (6,), "wrench", InvalidWrench)
    p = coordinates(point, "point", InvalidWrench, MAX_COORDINATE)
    c = cs.centroid
    F = w[:3]
    M_c = w[3:] + np.cross(p - c, F)
    L = _extent(cs)
    w_hat = np.concatenate([F, M_c / L])
    norm = float(np.linalg.norm(w_hat))
    if norm == 0.0:
        return 0.0
    G = cs.wrench_generators(c)
    G[3:] /= L
    return residual_to_cone(G / np.linalg.norm(G, axis=0), w_hat / norm)


def wrench_residual_lp(contact_set: ContactSet | Iterable[Contact], wrench, point) -> float:
    """Min |[Upsilon; Gamma] alpha - wrench|_1 over alpha >= 0, in wrench units (0 for feasible wrenches).

    The generators are scaled to unit norm; moments are about `point`. For a yes/no answer use
    `wrench_feasible_lp`, whose tolerance does not depend on the size of the wrench.
    """
    cs = _as_contact_set(contact_set)
    w = real_array(wrench, (6,), "wrench", InvalidWrench)
    G = cs.wrench_generators(coordinates(point, "point", InvalidWrench, MAX_COORDINATE))
    return residual_to_cone(G / np.linalg.norm(G, axis=0), w)


def _extent(cs: ContactSet) -> float:
    """The largest distance of a contact from the centroid, metres (1 m when all coincide)."""
    positions = np.stack([contact.position for contact in cs.contacts])
    L = float(np.max(np.linalg.norm(positions - cs.centroid, axis=1)))
    return L if L > 0.0 else 1.0


def _as_contact_set(value: object) -> ContactSet:
    if isinstance(value, ContactSet):
        return value
    if isinstance(value, Contact) or (isinstance(value, (list, tuple)) and all(isinstance(c, Contact) for c in value)):
        return ContactSet(value)
    raise InvalidContact(f"contact_set must be a ContactSet or a list of Contact, got {type(value).__name__}")
