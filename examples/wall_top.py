"""Scenario 2 of the paper (its Table I): Talos moving sideways while hanging from a wall top.

Six phases with exactly the table's contacts (8, 12, 10, 10, 12, 12): feet on the ground, on a
45° incline or on the wall's face (front edge only), hands on the wall top. For each: the WCM,
the shifted WCM and cdd's double description, timed in the same run, and whether the LP was
skipped (phase 6: only parallel planes). Every phase's W is then checked against the LP.

    python examples/wall_top.py --headless --html wall_top.html
"""

import sys

from _run import arguments, finish

from mcwcm.robots.report import run_scenario
from mcwcm.robots.scenarios import scenario

if __name__ == "__main__":
    args = arguments(__doc__.splitlines()[0])
    report = run_scenario(scenario("wall-top"), with_visuals=bool(args.html) or not args.headless)
    sys.exit(finish(report, args))
