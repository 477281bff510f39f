"""What both scenario examples share: their command line, the self-check and the playback."""

from __future__ import annotations

import argparse
import contextlib
import json

from mcwcm.robots.report import ScenarioReport, check_against_lp, replay, table


def arguments(description: str, argv=None) -> argparse.Namespace:
    """--headless (no live viewer), --html PATH (a replay page), --json PATH (the full record)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--headless", action="store_true", help="no live meshcat viewer")
    parser.add_argument("--html", metavar="PATH", help="write a self-contained replay page")
    parser.add_argument("--json", metavar="PATH", help="write the scenario's record as JSON")
    return parser.parse_args(argv)


def finish(report: ScenarioReport, args: argparse.Namespace) -> int:
    """Print the table, check every phase's W against the LP, write/show the replay. Exit status."""
    print(table(report))
    checks = check_against_lp(report.results)
    failed = [c for c in checks if c["disagreements"]]
    total = sum(c["checked"] for c in checks)
    if failed:
        print(f"self-check FAILED: W and the LP disagree in {[c['name'] for c in failed]}")
    else:
        print(f"self-check: every phase's W agrees with the LP on all {total} sampled wrenches "
              f"({min(c['checked'] for c in checks)}-{max(c['checked'] for c in checks)} per phase)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({**report.to_json(), "self_check": checks}, fh)
        print(f"record: {args.json}")
    if args.html:
        size = replay(report, args.html)
        print(f"replay page: {args.html} ({size / 1e6:.1f} MB)")
    if not args.headless:
        from mcwcm.robots.playback import live

        with contextlib.suppress(KeyboardInterrupt):
            live(report.scene, report.results, report.robot, cycles=None)
    return 1 if failed else 0
