"""Controllers by concern: CoM planning, whole-body control, closed-loop simulation, and the experiments pipeline.

Subpackages, each importing only those before it (docs/architecture.md): `solvers` (the QP
solvers planning and control share), `planning` (the CoM planner through contact phases, CasADi),
`control` (the whole-body QP with the WCM, proxsuite, its force-variable baseline, forces and
torques), `peers` (other people's controllers), `simulation` (the closed loop in Pinocchio and
MuJoCo) and `pipeline` (scenarios as planning problems, closed-loop runs, the demo, plots).

Installed as `mcwcm.controllers`. This package imports none of them itself: each name below is
imported from its subpackage when first read (PEP 562), so `import mcwcm.controllers.solvers`
loads the solvers alone, and CasADi, proxsuite and Pinocchio are imported when a plan is solved
or a controller is built, not before.
"""

from __future__ import annotations

from importlib import import_module

#: Each public name and the subpackage (or module) it comes from.
_SOURCES = {
    "Command": ".control",
    "ForceDistribution": ".control",
    "ForceDistributor": ".control",
    "ForceQP": ".control",
    "MotionReference": ".control",
    "QPStep": ".control",
    "Reference": ".control",
    "TaskSettings": ".control",
    "WholeBodyController": ".control",
    "WholeBodyQP": ".control",
    "distribute": ".control",
    "ClosedLoopRun": ".pipeline.closed_loop",
    "least_torque_ratio": ".pipeline.closed_loop",
    "prepare": ".pipeline.closed_loop",
    "run_closed_loop": ".pipeline.closed_loop",
    "torque_answer": ".pipeline.closed_loop",
    "CoMPlanner": ".planning",
    "ContactModel": ".planning",
    "ForceVariables": ".planning",
    "Plan": ".planning",
    "PlanCheck": ".planning",
    "PlannerOptions": ".planning",
    "RowMode": ".planning",
    "WCMRows": ".planning",
    "verify_plan": ".planning",
    "SimulationLog": ".simulation",
    "simulate": ".simulation",
}

__all__ = sorted(_SOURCES)


def __getattr__(name: str):
    """The public name `name`, imported from its subpackage on first use (and kept)."""
    source = _SOURCES.get(name)
    if source is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(source, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
