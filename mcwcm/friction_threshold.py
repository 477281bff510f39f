"""The smallest friction coefficient at which a contact configuration allows any CoM acceleration.

Raising μ widens every friction cone, so the classification "the force generators positively span
R³" is monotone in μ: once it holds it holds for every larger μ. The threshold is found by
bisection on a common μ given to every contact (positions, orientations and sides kept).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .contact_set import ContactSet
from .exceptions import InvalidContact
from .validation import positive_number

#: Relative width of the final bracket.
MU_REL_TOL = 1e-6
#: Smallest μ tried: if it holds there, the threshold is reported as (0, MU_FLOOR]. Far above the
#: 1e-9 inradius below which the force cone does not count as spanning R³.
MU_FLOOR = 1e-6


@dataclass(frozen=True)
class FrictionThreshold:
    """A bracket on the smallest μ allowing arbitrary CoM acceleration.

    Attributes:
        lower: Largest μ found where it does not hold (0.0 if it holds down to `MU_FLOOR`).
        upper: Smallest μ found where it holds.
    """

    lower: float
    upper: float

    @property
    def vanishes(self) -> bool:
        """True when it holds down to `MU_FLOOR`: any friction at all is enough."""
        return self.lower == 0.0


def with_mu(contact_set: ContactSet, mu: float) -> ContactSet:
    """The same contacts, every one with friction coefficient `mu`."""
    return ContactSet(dataclasses.replace(c, mu=mu) for c in contact_set)


def friction_threshold(contact_set: ContactSet, mu_max: float | None = None, rel_tol: float = MU_REL_TOL) -> FrictionThreshold | None:
    """Bisection for the smallest μ with arbitrary CoM acceleration.

    Args:
        contact_set: The contacts (their μ are replaced by the common μ tried).
        mu_max: Upper end of the search (default: the largest μ in the set).
        rel_tol: Stop when upper - lower <= rel_tol * upper.

    Returns:
        The bracket, or None when even `mu_max` does not allow arbitrary CoM acceleration.
    """
    hi = max(c.mu for c in contact_set) if mu_max is None else positive_number(mu_max, "mu_max", InvalidContact)
    if not with_mu(contact_set, hi).allows_arbitrary_com_acceleration():
        return None
    if with_mu(contact_set, MU_FLOOR).allows_arbitrary_com_acceleration():
        return FrictionThreshold(0.0, MU_FLOOR)
    lo = MU_FLOOR
    while hi - lo > rel_tol * hi:
        mid = 0.5 * (lo + hi)
        if with_mu(contact_set, mid).allows_arbitrary_com_acceleration():
            hi = mid
        else:
            lo = mid
    return FrictionThreshold(lo, hi)
