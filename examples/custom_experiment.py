"""A custom experiment: the chimney in MuJoCo, its CoM re-planned by the MPC, pushed in its second phase."""
import sys

from mcwcm.controllers.pipeline import MPC, Disturbances, Experiment, MuJoCo, Push
from mcwcm.robots.scenarios import scenario

push = Push(time=4.0, force=(100.0, 0.0, 0.0), duration=0.1)  # 100 N on the pelvis for 0.1 s, 1 s into phase 2
experiment = Experiment(scenario("chimney"), controller=MPC(), simulator=MuJoCo(), disturbances=Disturbances(pushes=(push,)))
result = experiment.run()
for p in result.phases:
    print(f"{p.name[:44]:<44} tracking {p.tracking_max_mm:5.1f} mm, slip {p.slip_max_mm:4.2f} mm, {p.qp_failures} QP failures")
ok = result.completed and not result.fell and result.slip_max_mm <= 5.0
print("completed, no phase slipped past 5 mm" if ok else f"FAILED: {result.stopped or 'slipped'}")
sys.exit(0 if ok else 1)
