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
from cip_tamp.cli.goal_args import add_goal_arguments, resolve_goal


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_goal_arguments(parser)
    parser.add_argument("--seed", type=non_negative_int, default=0, help="scene seed (default: 0)")
    parser.add_argument("--profile", type=Path, help="task-planner profile (default: planner/task.yaml)")
    parser.add_argument("--json", action="store_true",
                        help='print the plan as one JSON list of steps, e.g. ["open_door door1", ...]')


def run(args: argparse.Namespace) -> int:
    domain_name, _, goal = resolve_goal(args)
    # Imported once the goal parses: a malformed goal is refused before the scene (pinocchio) loads.
    from cip_tamp.scene.domain import load_domain
    from cip_tamp.tamp import SkillLibrary, load_planning_domain, load_task_profile, plan_task
    from cip_tamp.tamp.scene_view import SceneView

    scene_domain = load_domain(domain_name)
    world = SceneView(scene_domain, scene_domain.sample_scene(args.seed))
    plan = plan_task(load_planning_domain(domain_name), SkillLibrary.load(args.skills), world, goal,
                     load_task_profile(args.profile))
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
