"""``cip-tamp plan``: ground a domain's scene, plan a PDDL goal over the skill library, print the plan.

The plan goes to stdout one action per line with its objects (``open_door door1``); a summary goes to
stderr. The state is grounded from the scene as a freshly reset world holds it (every part closed).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cip_tamp.scene.domain import load_domain
from cip_tamp.tamp import SkillLibrary, load_planning_domain, load_task_profile, parse_goal, plan_task
from cip_tamp.tamp.goals import GoalError, read_problem_file
from cip_tamp.tamp.scene_view import SceneView


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--domain", help="domain name (a folder in domains/); default: the problem file's")
    goal = parser.add_mutually_exclusive_group(required=True)
    goal.add_argument("--goal", help='PDDL goal, e.g. "(open drawer1)" or "(and (open door1) (open drawer1))"')
    goal.add_argument("--problem", type=Path, help="PDDL problem file with (:domain ...) and (:goal ...)")
    parser.add_argument("--skills", type=Path, help="skill library folder (default: the data folder's skills/)")
    parser.add_argument("--seed", type=int, default=0, help="scene seed (default: 0)")
    parser.add_argument("--profile", type=Path, help="task-planner profile (default: planner/task.yaml)")


def run(args: argparse.Namespace) -> int:
    if args.problem is not None:
        domain_name, goal = read_problem_file(args.problem)
        if args.domain is not None and args.domain != domain_name:
            raise GoalError(f"{args.problem}: is for domain '{domain_name}', not '{args.domain}'")
    elif args.domain is None:
        raise GoalError("--domain is required with --goal")
    else:
        domain_name, goal = args.domain, parse_goal(args.goal)
    scene_domain = load_domain(domain_name)
    world = SceneView(scene_domain, scene_domain.sample_scene(args.seed))
    plan = plan_task(load_planning_domain(domain_name), SkillLibrary.load(args.skills), world, goal,
                     load_task_profile(args.profile))
    for step in plan.steps:
        print(step)
    summary = f"{len(plan.steps)} step(s)" if plan.steps else "the goal already holds: empty plan"
    print(f"# {summary}; {plan.engine}, grounding {plan.grounding_s * 1e3:.1f} ms, planning "
          f"{plan.planning_s * 1e3:.0f} ms", file=sys.stderr)
    return 0
