"""Scenario 1 of the paper: Talos climbing between two parallel vertical walls.

Three stances of the climbing cycle, found by IK on Talos's own geometry: feet edges only (4
contacts), feet and hands (12), hands only (8). Each is classified (any CoM acceleration?), timed
against the paper's LP times, given its friction threshold, and pushed apart until IK no longer
reaches both walls. Every phase's W is then checked against the LP on sampled wrenches.

    python examples/chimney.py --headless --html chimney.html
"""

import sys

from _run import arguments, finish

from mcwcm.robots.report import run_scenario
from mcwcm.robots.scenarios import scenario

if __name__ == "__main__":
    args = arguments(__doc__.splitlines()[0])
    report = run_scenario(scenario("chimney"), with_visuals=bool(args.html) or not args.headless)
    for phase in report.phases:
        limit = phase["spacing_limit"]
        print(f"{phase['name']}: stance found up to {limit['reached_m']:.2f} m of spacing, not at {limit['lost_m']:.2f} m")
    sys.exit(finish(report, args))
