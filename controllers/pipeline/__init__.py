"""The experiments layer: an experiment as one value, its closed-loop run and result, the demo, sweeps, plots.

`Experiment` describes one run (scenario, robot, controller, simulator, reference, disturbances,
phase duration) and `Experiment.run()` returns its `ExperimentResult`; `experiment_file` reads
and writes experiments as YAML or JSON. Beneath it, `scenario_plan` turns a scenario's stances
into a planning problem and a plan, `closed_loop` runs a controller along it in a simulator and
answers the torque question, `motion_demo` is what `mcwcm demo` runs, `robustness` sweeps
disturbances on Dask, and `plot` draws plans and runs. May import every layer below it.
"""

from ..simulation.disturbances import Disturbances, ModelError, Push, Sensing
from ..simulation.mujoco_model import FrictionCone
from ..simulation.simulator import MuJoCo, Welded
from .closed_loop import ReferenceMode
from .controller_spec import MPC, Tracking, TSIDPeer
from .experiment import Experiment, Prepared
from .experiment_file import load_experiment, save_experiment
from .experiment_result import ExperimentResult, PhaseOutcome, RunTimings

__all__ = ["MPC", "Disturbances", "Experiment", "ExperimentResult", "FrictionCone", "ModelError", "MuJoCo", "PhaseOutcome",
           "Prepared", "Push", "ReferenceMode", "RunTimings", "Sensing", "TSIDPeer", "Tracking", "Welded", "load_experiment",
           "save_experiment"]
