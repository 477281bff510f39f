"""The controllers an experiment can run, as values: what gives the whole-body QP its CoM, and with which contacts.

- `Tracking()`: the whole-body controller tracks the reference's CoM (the offline plan);
- `MPC()`: the same controller, its CoM re-planned every `HorizonSettings.replan_every` seconds
  by the receding-horizon planner (`planning.receding_horizon`), which has contacts of its own;
- `TSIDPeer()`: TSID itself (`peers.TSIDController`, in TSID's own environment), the peer the
  project compares with.

Each carries its contact model (`planning.contact_model`: the WCM's rows or contact-force
variables, with their options), so a setting one controller does not have cannot be given to
it. `build` makes the controller for a reference; strings name these only in files and on the
command line (`by_name`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from mcwcm.exceptions import InvalidArgument

from ..planning.contact_model import CONTACT_MODELS, FORCE_VARIABLES, WCM_ROWS, ContactModel, ForceVariables, contact_model_named
from ..planning.receding_horizon import HorizonSettings, MPCOptions


@dataclass(frozen=True)
class Tracking:
    """The whole-body controller tracking the reference's CoM.

    Attributes:
        contact_model: The whole-body QP's contacts (`WCM_ROWS`, the paper's; or force
            variables, the baseline, optionally keeping torques within the effort limits).
    """

    contact_model: ContactModel = WCM_ROWS

    def __post_init__(self) -> None:
        _model(self.contact_model, "controller.contact_model")

    @property
    def name(self) -> str:
        """``"tracking"``."""
        return "tracking"

    def build(self, robot, reference, contact_sets, settings=None):
        """The `WholeBodyController` along `reference` (contact sets per phase, true μ; `TaskSettings`)."""
        from ..control.controller import WholeBodyController

        return WholeBodyController(robot, reference, contact_sets, self.contact_model, settings=settings)


@dataclass(frozen=True)
class MPC:
    """The whole-body controller with its CoM re-planned by the receding-horizon planner.

    Attributes:
        contact_model: The whole-body QP's contacts.
        horizon_model: The re-plan's contacts: the WCM's rows (lazy) or force variables (the baseline).
        settings: The planner's `HorizonSettings`.
    """

    contact_model: ContactModel = WCM_ROWS
    horizon_model: ContactModel = WCM_ROWS
    settings: HorizonSettings = field(default_factory=HorizonSettings)

    def __post_init__(self) -> None:
        _model(self.contact_model, "controller.contact_model")
        _model(self.horizon_model, "controller.horizon_model")
        if isinstance(self.horizon_model, ForceVariables) and self.horizon_model.torque_limits:
            raise InvalidArgument("controller.horizon_model: the re-plan has no joint torques to limit")
        if not isinstance(self.settings, HorizonSettings):
            raise InvalidArgument(f"controller.settings must be a HorizonSettings, got {type(self.settings).__name__}")

    @property
    def name(self) -> str:
        """``"mpc"``."""
        return "mpc"

    def build(self, robot, reference, contact_sets, settings=None):
        """The `WholeBodyController` along `reference`, fed by its MPC."""
        from ..control.controller import WholeBodyController
        return WholeBodyController(robot, reference, contact_sets, self.contact_model, settings=settings,
                                   mpc=MPCOptions(self.horizon_model, self.settings))


@dataclass(frozen=True)
class TSIDPeer:
    """TSID's own controller (`peers.TSIDController`): the same tasks, in TSID's environment."""

    @property
    def name(self) -> str:
        """``"tsid"``."""
        return "tsid"

    @property
    def contact_model(self) -> ContactModel:
        """TSID holds its contacts as force variables (its `Contact6d` and point contacts)."""
        return FORCE_VARIABLES

    def build(self, robot, reference, contact_sets, settings=None):
        """The `TSIDController` along `reference` (close it after the run: it is a server)."""
        from ..peers.tsid_controller import TSIDController

        return TSIDController(robot, reference, contact_sets, settings=settings)


#: The controllers by the name files and the command line use.
CONTROLLERS = {"tracking": Tracking, "mpc": MPC, "tsid": TSIDPeer}


def by_name(name: str, contact: str | None = None, horizon: str | None = None, torque_limits: bool = False):
    """The controller a file or the command line names, with its contact models by name.

    Args:
        name: ``"tracking"``, ``"mpc"`` or ``"tsid"``.
        contact: The whole-body QP's contacts, ``"wcm"`` or ``"forces"`` (None: the WCM's).
        horizon: The MPC's, ``"wcm"`` or ``"forces"`` (MPC only; None: the WCM's).
        torque_limits: The force variables keep the torques within the effort limits.

    Raises:
        InvalidArgument: An unknown name, or a setting that controller does not have.
    """
    kind = CONTROLLERS.get(name)
    if kind is None:
        raise InvalidArgument(f"controller must be one of {list(CONTROLLERS)}, got {name!r}")
    if kind is TSIDPeer:
        if contact is not None or horizon is not None or torque_limits:
            raise InvalidArgument("controller 'tsid' is TSID's own: it takes no contact model, horizon or torque limits")
        return TSIDPeer()
    model = WCM_ROWS if contact is None and not torque_limits else contact_model_named(contact or WCM_ROWS.name, torque_limits)
    if kind is Tracking:
        if horizon is not None:
            raise InvalidArgument("the horizon's contacts are the MPC's: use controller 'mpc'")
        return Tracking(model)
    return MPC(model, WCM_ROWS if horizon is None else contact_model_named(horizon))


def _model(value: object, what: str) -> None:
    if not isinstance(value, CONTACT_MODELS):
        raise InvalidArgument(f"{what} must be a contact model (WCMRows() or ForceVariables()), got {value!r}")
    if not value.torques:
        raise InvalidArgument(f"{what}: a closed loop drives the motors, so its controller computes torques (torques=True)")
