"""The whole-body controller's tasks: each a small object that turns a tick's terms into weighted rows in q̈.

A task is A q̈[cols] = b with a weight; the QP's cost is Σ weight |A q̈ - b|², and a strict task
is an equality constraint instead. Every task satisfies the `Task` Protocol (`name`, `weight`,
`strict`, `rows(terms, ref)`); `TaskSettings` holds the gains and weights and builds the tasks
once per controller (`TaskSettings.tasks`), so a tick reads no table.
"""

from .angular_momentum_task import AngularMomentumTask
from .base_orientation_task import BaseOrientationTask
from .com_task import CoMTask
from .posture_task import PostureTask
from .swing_task import SwingTask
from .task import Task, TaskRows
from .task_settings import TASKS, TaskSettings

__all__ = ["TASKS", "AngularMomentumTask", "BaseOrientationTask", "CoMTask", "PostureTask", "SwingTask", "Task",
           "TaskRows", "TaskSettings"]
