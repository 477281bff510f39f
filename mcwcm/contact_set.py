"""A set of point contacts: the generator matrices of eq. 4, the first case, and the WCM."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from .cone import cone_facets
from .contacts import Contact
from .exceptions import InvalidContact, InvalidWrench
from .force_cone import ForceCone, classify_force_cone
from .limits import MAX_CONTACTS, MAX_COORDINATE, MAX_GENERATORS
from .linalg import rotation_from_z
from .lp import paper_lp
from .validation import cheap_array, coordinates, real_array, rotation_matrix, sequence_of
from .wcm import WCM

#: How many points a set remembers its WCM about. A scenario asks about each stance's CoM from
#: the report, the planner and the controller (the same set, the same point); a few more cover
#: callers that ask about several points in turn.
WCM_CACHE_SIZE = 8


@dataclass(frozen=True, eq=False)
class ContactSet:
    """An immutable, non-empty set of point contacts.

    Attributes:
        contacts: The contacts, in order; generator j belongs to contact `generator_owner[j]`.
    """

    contacts: tuple[Contact, ...]

    def __init__(self, contacts: Iterable[Contact]) -> None:
        if isinstance(contacts, Contact):
            contacts = [contacts]
        items = sequence_of(contacts, Contact, "contacts", "contact", InvalidContact, MAX_CONTACTS)
        sides = [c.sides for c in items]
        if sum(sides) > MAX_GENERATORS:
            raise InvalidContact(
                f"contacts have {sum(sides)} pyramid edges in all, more than the {MAX_GENERATORS} mcwcm answers for in "
                f"bounded time (see mcwcm.limits): use fewer sides or fewer contacts"
            )
        # one array from the list, transposed and copied to C order: the same values and layout as
        # np.stack(..., axis=1), for a third of its cost (np.stack checks and reshapes every item)
        U = np.concatenate([c.force_generators() for c in items], axis=1)
        owner = np.repeat(np.arange(len(items)), sides)
        positions = np.array([c.position for c in items]).T.copy()
        P = positions[:, owner]
        normals = np.array([c.rotation for c in items])[:, :, 2].T.copy()  # the third columns: each contact's normal
        centroid = positions.mean(axis=1)
        for arr in (U, P, owner, normals, centroid):
            arr.flags.writeable = False
        d = self.__dict__  # a frozen dataclass's fields, set once here
        d.update(contacts=items, _U=U, _P=P, generator_owner=owner, _normals=normals, _centroid=centroid, _force_cone=None,
                 _wcms={})

    def __len__(self) -> int:
        return len(self.contacts)

    def __iter__(self) -> Iterator[Contact]:
        return iter(self.contacts)

    @property
    def n_generators(self) -> int:
        """N, the total number of pyramid edges."""
        return self._U.shape[1]

    @property
    def centroid(self) -> np.ndarray:
        """The mean of the contact positions. Shape (3,), world frame, metres, read-only.

        The WCM is computed with moments about this point and then shifted (eq. 14) to the point
        asked for: near the contacts, forces and moments are of comparable size and the hull is
        well conditioned however far away that point is.
        """
        return self._centroid

    @property
    def normals(self) -> np.ndarray:
        """The contacts' unit normals, one column per contact. Shape (3, n), world frame, read-only."""
        return self._normals

    def force_generators(self) -> np.ndarray:
        """The paper's Upsilon: every pyramid edge in the world frame. Shape (3, N), read-only."""
        return self._U

    def wrench_generators(self, point) -> np.ndarray:
        """[Upsilon; Gamma] about a point (eq. 4). Shape (6, N), world frame, moments about `point`.

        Args:
            point: Shape (3,), world frame, metres.
        """
        p = cheap_array(point, (3,), "point", InvalidWrench)
        if not float(np.abs(p).max()) <= MAX_COORDINATE:
            coordinates(point, "point", InvalidWrench, MAX_COORDINATE)  # raises, naming the field
        r = self._P - p[:, None]
        U = self._U
        G = np.empty((6, U.shape[1]))
        G[:3] = U
        G[3] = r[1] * U[2] - r[2] * U[1]
        G[4] = r[2] * U[0] - r[0] * U[2]
        G[5] = r[0] * U[1] - r[1] * U[0]
        return G

    def force_cone(self) -> ForceCone:
        """The first-case classification (computed once per set). See `mcwcm.force_cone`."""
        if self._force_cone is None:
            object.__setattr__(self, "_force_cone", classify_force_cone(self._U, self._normals))
        return self._force_cone

    def allows_arbitrary_com_acceleration(self) -> bool:
        """True when the force generators positively span R^3, so any CoM acceleration is feasible.

        Decided exactly, with the tolerance `mcwcm.tolerances.FORCE_SPAN_TOL` on the inradius of
        the unit generators' hull: a configuration only 1e-9 away from losing the property is
        reported as not having it. The moment is not free for all that: see `wcm`.
        """
        return self.force_cone().arbitrary

    def paper_lp(self) -> tuple[np.ndarray, float]:
        """The paper's LP of eq. 5 on these contacts: (v, s), solved with HiGHS. Not the fast path."""
        return paper_lp(self._U)

    def wcm(self, point) -> WCM:
        """The wrench constraint matrix with moments about `point` (normally the CoM).

        Args:
            point: Shape (3,), world frame, metres.

        Returns:
            A WCM, exact and minimal: one unit row per facet of the contact wrench cone, plus
            equality pairs when the cone is lower-dimensional. The rows are computed about the
            contacts' `centroid` and shifted to `point` by eq. 14. The set is immutable, so it
            remembers the WCM about each of the last WCM_CACHE_SIZE points it was asked about:
            the same set asked about the same point gives the same WCM, computed once.

        Raises:
            InvalidWrench: point is not finite or lies outside ±MAX_COORDINATE (`mcwcm.limits`).
            SolverError: Qhull or HiGHS failed, or the rows failed the generator check.
        """
        p = coordinates(point, "point", InvalidWrench, MAX_COORDINATE)
        key = p.tobytes()
        known = self._wcms.get(key)
        if known is not None:
            return known
        result = self._compute_wcm(p)
        if len(self._wcms) >= WCM_CACHE_SIZE:
            self._wcms.pop(next(iter(self._wcms)))  # the oldest point
        self._wcms[key] = result
        return result

    def _compute_wcm(self, p: np.ndarray) -> WCM:
        c = self.centroid
        fc = self.force_cone()
        G = self.wrench_generators(c)
        y = frame = None
        if fc.v is not None:
            y = np.concatenate([fc.v, np.zeros(3)])
            frame = np.zeros((6, 5))
            frame[:3, :2] = rotation_from_z(fc.v)[:, :2]  # the paper's R_v frame, eqs. 7-8
            frame[3:, 2:] = np.eye(3)
        facets = cone_facets(G, y, frame)
        W = facets.inequalities
        if facets.equalities.shape[0]:
            W = np.vstack([W, facets.equalities, -facets.equalities])
        return WCM._trusted(W, c.copy(), facets.equalities.shape[0], facets.lineality, fc).shift(p - c)

    def transformed(self, rotation, translation) -> ContactSet:
        """The same contacts moved rigidly: x -> rotation @ x + translation (world frame).

        Args:
            rotation: Shape (3, 3), a rotation.
            translation: Shape (3,), metres.
        """
        R = rotation_matrix(rotation, "rotation", InvalidContact)
        t = real_array(translation, (3,), "translation", InvalidContact)
        return ContactSet(dataclasses.replace(c, position=R @ c.position + t, rotation=R @ c.rotation) for c in self.contacts)

    def __repr__(self) -> str:
        return f"ContactSet({len(self.contacts)} contacts, {self.n_generators} generators)"
