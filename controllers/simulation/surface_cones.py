"""Each welded surface's own friction cone: is its simulated wrench one its contacts can produce?"""

from __future__ import annotations

import numpy as np

from mcwcm.contact_set import ContactSet


def surface_cones(contact_set: ContactSet, origins: dict) -> dict:
    """Per surface, the WCM of its own contacts about `origins[surface]` (Shape (3,))."""
    return {s: ContactSet([c for c in contact_set if c.surface == s]).wcm(origin) for s, origin in origins.items()}


def cone_margins(cones: dict, wrenches: dict, weight: float) -> dict:
    """Surface -> the margin of its wrench in its cone, in units of the robot's weight (N).

    Args:
        cones: From `surface_cones`, about the same origins as the wrenches' moments.
        wrenches: Surface -> Shape (6,), world axes.
        weight: m |g|, newtons.
    """
    return {s: cones[s].margin(w) / weight for s, w in wrenches.items()}


def worst_margin(margins: dict) -> float:
    """The smallest margin (inf with no surface in contact)."""
    return min(margins.values(), default=np.inf)
