"""Contact phases as plain data: what scenarios, the planner and the controller share.

A motion is a sequence of `ContactPhase`: for each, how long it lasts and which contacts hold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact_set import ContactSet
from .exceptions import InvalidContact
from .validation import positive_number, sequence_of


@dataclass(frozen=True, eq=False)
class ContactPhase:
    """One phase of a motion.

    Attributes:
        duration: Seconds, > 0.
        contact_set: The contacts that hold throughout the phase.
        name: Free text, used in messages and outputs.
    """

    duration: float
    contact_set: ContactSet
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", positive_number(self.duration, f"phase {self.name!r}.duration", InvalidContact))
        if not isinstance(self.contact_set, ContactSet):
            raise InvalidContact(f"phase {self.name!r}.contact_set must be a ContactSet, got {type(self.contact_set).__name__}")
        if not isinstance(self.name, str):
            raise InvalidContact(f"phase name must be a string, got {self.name!r}")


def check_sequence(phases) -> tuple[ContactPhase, ...]:
    """The phases as a tuple, checked: at least one, each a ContactPhase.

    Raises:
        InvalidContact: Empty, or an item is not a ContactPhase.
    """
    return sequence_of(phases, ContactPhase, "phases", "ContactPhase", InvalidContact)


def switch_times(phases) -> np.ndarray:
    """Start of each phase and end of the last, seconds: Shape (len(phases) + 1,)."""
    return np.concatenate([[0.0], np.cumsum([p.duration for p in check_sequence(phases)])])
