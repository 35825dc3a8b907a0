"""``cip-tamp plan``: ground a domain's scene, plan a PDDL goal over the skill library, print the plan.

The plan goes to stdout one action per line with its objects (``open_door door1``), or with ``--json``
as one JSON list of those step strings (for scripts); a summary goes to stderr. The state is grounded
from the scene as a freshly reset world holds it (its ``initial`` state; every part closed by default).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cip_tamp.cli.arg_types import non_negative_int
from cip_tamp.cli.goal_args import add_goal_arguments, plan_in_reset_scene, resolve_goal
from cip_tamp.cli.skill_args import load_library, tell_shadowed


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_goal_arguments(parser)
    parser.add_argument("--seed", type=non_negative_int, default=0, help="scene seed (default: 0)")
    parser.add_argument("--profile", type=Path, help="task-planner profile (default: planner/task.yaml)")
    parser.add_argument("--json", action="store_true",
                        help='print the plan as one JSON list of steps, e.g. ["open_door door1", ...]')


def run(args: argparse.Namespace) -> int:
    domain_name, _, goal = resolve_goal(args)
    library = load_library(args)
    plan = plan_in_reset_scene(domain_name, goal, library, args.seed, args.profile)
    tell_shadowed(library)
    steps = [str(step) for step in plan.steps]
    if args.json:
        print(json.dumps(steps))
    else:
        for step in steps:
            print(step)
    summary = f"{len(plan.steps)} step(s)" if plan.steps else "the goal already holds: empty plan"
    print(f"# {summary}; {plan.engine}, grounding {plan.grounding_s * 1e3:.1f} ms, planning "
          f"{plan.planning_s * 1e3:.0f} ms", file=sys.stderr)
    return 0
