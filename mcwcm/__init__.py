"""mcwcm: which CoM motions a multi-contact configuration allows, as wrench constraint matrices.

After Nikolic, Borovac, Rakovic and Zigic, "Increased Mobility in Presence of Multiple Contacts".
"""

from .contact_set import ContactSet
from .contacts import Contact, point_contact, polygon, pyramid_generators_local, rectangle
from .exceptions import (
    ConfigError,
    InvalidArgument,
    InvalidConfiguration,
    InvalidContact,
    InvalidWrench,
    McwcmError,
    MissingDependency,
    SolverError,
    UnknownName,
    UnreachableComTarget,
    UnreachableStance,
)
from .feasibility import wrench_feasible_lp, wrench_relative_residual_lp, wrench_residual_lp
from .force_cone import ForceCone
from .phases import ContactPhase
from .wcm import GRAVITY, WCM

__version__ = "0.1.0"

__all__ = [
    "GRAVITY",
    "WCM",
    "ConfigError",
    "Contact",
    "ContactPhase",
    "ContactSet",
    "ForceCone",
    "InvalidArgument",
    "InvalidConfiguration",
    "InvalidContact",
    "InvalidWrench",
    "McwcmError",
    "MissingDependency",
    "SolverError",
    "UnknownName",
    "UnreachableComTarget",
    "UnreachableStance",
    "point_contact",
    "polygon",
    "pyramid_generators_local",
    "rectangle",
    "wrench_feasible_lp",
    "wrench_relative_residual_lp",
    "wrench_residual_lp",
]
