"""The experiments layer: scenarios as planning problems, closed-loop runs, the torque answer, the demo, plots.

`scenario_plan` turns a scenario's stances into a planning problem and a plan; `closed_loop`
prepares and runs the controller in simulation and answers the torque question; `motion_demo` is
what `mcwcm demo` runs; `plot` draws plans and runs. May import every layer below it.
"""
