"""How contacts enter a problem: the WCM rows (the paper's) or contact forces as variables (the baseline).

A contact model is a value that the CoM planner (`com_planner`), the receding-horizon planner
(`receding_horizon`) and the whole-body controller (`control.controller`) are given, and each of
them picks its own code for it (`functools.singledispatch`, docs/architecture.md): no consumer
compares names. The options a model has are the ones that make sense with it, so that an invalid
combination cannot be built: `WCMRows` has the planner's row mode and the controller's choice to
skip its torques, `ForceVariables` the controller's torque limits.

- `WCMRows`: the phase's WCM, computed once and shifted to the CoM (eq. 14), as rows on the
  contact wrench [m (c̈ - g); L̇]: in the planner's NLP, the MPC's QPs and the whole-body QP (on
  the centroidal momentum rate).
- `ForceVariables`: one α >= 0 per friction-pyramid generator (or one force per contact point in
  the whole-body QP) and the Newton-Euler equations as equalities.

`name` (``"wcm"`` / ``"forces"``) is what JSON and labels show; a string becomes a model only in
the CLI and the file readers (`CONTACT_MODELS`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import ClassVar, Protocol

from mcwcm.exceptions import InvalidArgument


class RowMode(enum.Enum):
    """How the CoM planner imposes the WCM rows (`WCMRows.rows`).

    Attributes:
        LAZY: Each knot starts with a few rows and gains the rows an answer violates, until none
            is (`com_planner`, `working_set`): the full-row problem's answer, sooner.
        ALL: Every row at every knot, in one solve (for comparison).
    """

    LAZY = "lazy"
    ALL = "all"


class ContactModel(Protocol):
    """What the planner, the MPC and the controller are given as their contacts.

    Attributes:
        name: ``"wcm"`` or ``"forces"``: the model in JSON and labels.
        label: `name` and the options that change what a run does (``"forces + torque limits"``).
        torques: The controller computes joint torques (False: q̈ and the wrench only).
    """

    name: ClassVar[str]

    @property
    def label(self) -> str:
        """`name` with the options a label shows."""
        ...

    @property
    def torques(self) -> bool:
        """The controller computes joint torques."""
        ...


def _flag(value, field: str) -> None:
    if not isinstance(value, bool):
        raise InvalidArgument(f"{field} must be True or False, got {value!r}")


@dataclass(frozen=True)
class WCMRows:
    """The paper's contact model: the WCM's rows on the CoM's (centroidal) wrench.

    Attributes:
        rows: How the CoM planner imposes them (`RowMode`; the MPC's rows are always lazy, the
            whole-body QP's a subset checked against all, `whole_body_qp.ACTIVE_ROWS`).
        torques: False: the controller skips the force distribution and inverse dynamics, for a
            caller that wants q̈ (and the certified wrench) only; its commands have no τ.

    Raises:
        InvalidArgument: `rows` not a `RowMode`, or `torques` not a bool.
    """

    name: ClassVar[str] = "wcm"
    rows: RowMode = RowMode.LAZY
    torques: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.rows, RowMode):
            raise InvalidArgument(f"WCMRows.rows must be a RowMode ({', '.join(m.name for m in RowMode)}), got {self.rows!r}")
        _flag(self.torques, "WCMRows.torques")

    @property
    def label(self) -> str:
        """``"wcm"``."""
        return self.name


@dataclass(frozen=True)
class ForceVariables:
    """The baseline contact model: contact forces as variables, Newton-Euler as equalities.

    Attributes:
        torque_limits: The controller keeps every joint torque within the URDF's effort limits
            (constraints of its QP); the planners do not model torques.

    Raises:
        InvalidArgument: `torque_limits` not a bool.
    """

    name: ClassVar[str] = "forces"
    torque_limits: bool = False

    def __post_init__(self) -> None:
        _flag(self.torque_limits, "ForceVariables.torque_limits")

    @property
    def label(self) -> str:
        """``"forces"`` or ``"forces + torque limits"``."""
        return self.name + (" + torque limits" if self.torque_limits else "")

    @property
    def torques(self) -> bool:
        """True: the force-variable QP gives its torques with its forces."""
        return True


#: The paper's contact model with its defaults (lazy rows, torques): the planners' and controller's default.
WCM_ROWS = WCMRows()
#: The baseline with its defaults (no torque limits).
FORCE_VARIABLES = ForceVariables()
#: Every contact model, for the readers of names (the CLI): ``{m.name: m for m in CONTACT_MODELS}``.
CONTACT_MODELS: tuple[type, ...] = (WCMRows, ForceVariables)


def unknown_contact_model(value, field: str = "contact_model") -> InvalidArgument:
    """The error for a value that is no contact model (what a consumer's dispatch raises)."""
    names = " or ".join(f"{m.__name__}(...)" for m in CONTACT_MODELS)
    return InvalidArgument(f"{field} must be {names}, got {value!r}")


def check_contact_model(value, field: str = "contact_model") -> ContactModel:
    """`value` if it is one of `CONTACT_MODELS`.

    Raises:
        InvalidArgument: It is not (a name such as ``"wcm"`` included: the CLI converts those).
    """
    if not isinstance(value, CONTACT_MODELS):
        raise unknown_contact_model(value, field)
    return value


def contact_model_named(name: str, torque_limits: bool = False) -> ContactModel:
    """The contact model a file or the command line names (``"wcm"`` or ``"forces"``), for its readers.

    Raises:
        InvalidArgument: An unknown name, or torque limits asked of the WCM rows (they are the
            force variables' option).
    """
    kinds = {m.name: m for m in CONTACT_MODELS}
    kind = kinds.get(name)
    if kind is None:
        raise InvalidArgument(f"contact model must be one of {list(kinds)}, got {name!r}")
    if kind is ForceVariables:
        return ForceVariables(torque_limits=torque_limits)
    if torque_limits:
        raise InvalidArgument("torque_limits needs the force variables: use contact model 'forces'")
    return WCMRows()
