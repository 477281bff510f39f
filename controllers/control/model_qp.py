"""The whole-body QP of each contact model: `WholeBodyQP` for `WCMRows`, `ForceQP` for `ForceVariables`.

The contact models live in the planning layer, which cannot import this one; so the control
layer registers its QP per model class (`functools.singledispatch`) instead of the model naming
it, and a model without a QP here is refused with the field named.
"""

from __future__ import annotations

import functools

from ..planning.contact_model import ForceVariables, WCMRows, unknown_contact_model
from .force_qp import ForceQP
from .qp_step import WholeBodyQPSolver
from .tasks import TaskSettings
from .whole_body_qp import WholeBodyQP


@functools.singledispatch
def whole_body_qp(model, robot, wcms, contact_sets, settings: TaskSettings, dt: float) -> WholeBodyQPSolver:
    """The controller QP of `model`.

    Args:
        model: A contact model (`planning.contact_model`).
        robot: The robot.
        wcms: Per phase, its `WCM` (about any point; shifted every tick).
        contact_sets: Per phase, its `ContactSet` (μ as the controller uses it).
        settings: Task gains, weights and priorities.
        dt: Control period, seconds.

    Raises:
        InvalidArgument: `model` is no contact model.
    """
    raise unknown_contact_model(model)


@whole_body_qp.register(WCMRows)
def _wcm_rows_qp(model: WCMRows, robot, wcms, contact_sets, settings: TaskSettings, dt: float) -> WholeBodyQPSolver:
    return WholeBodyQP(robot, wcms, settings, dt)


@whole_body_qp.register(ForceVariables)
def _force_variables_qp(model: ForceVariables, robot, wcms, contact_sets, settings: TaskSettings, dt: float) -> WholeBodyQPSolver:
    return ForceQP(robot, contact_sets, settings, dt, model.torque_limits)
