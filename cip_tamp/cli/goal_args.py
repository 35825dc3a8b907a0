"""The goal options shared by ``plan``, ``run``, ``demo`` and ``evaluate``: a domain and a PDDL goal."""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.pddl import Formula
from cip_tamp.tamp.goals import GoalError, parse_goal, read_problem_file


def add_goal_arguments(parser: argparse.ArgumentParser, required: bool = True) -> None:
    parser.add_argument("--domain", help="domain name (a folder in domains/); default: the problem file's")
    goal = parser.add_mutually_exclusive_group(required=required)
    goal.add_argument("--goal", help='PDDL goal, e.g. "(open drawer1)" or "(and (open door1) (open drawer1))"')
    goal.add_argument("--problem", type=Path, help="PDDL problem file with (:domain ...) and (:goal ...)")
    parser.add_argument("--skills", type=Path, help="skill library folder (default: the data folder's skills/)")


def resolve_goal(args: argparse.Namespace) -> tuple[str, str, Formula]:
    """(domain name, goal text, parsed goal) from ``--domain`` with ``--goal`` or ``--problem``."""
    if args.problem is not None:
        domain_name, goal = read_problem_file(args.problem)
        if args.domain is not None and args.domain != domain_name:
            raise GoalError(f"{args.problem}: is for domain '{domain_name}', not '{args.domain}'")
        return domain_name, str(args.problem), goal
    if args.domain is None:
        raise GoalError("--domain is required with --goal")
    return args.domain, args.goal, parse_goal(args.goal)


def check_goal(domain_name: str, goal: Formula, skills: Path | None, seed: int) -> None:
    """Plan ``goal`` in the scene of ``seed`` as a reset world holds it, without a simulator: what a run would
    refuse up front (an unknown or broken domain, a missing or tampered skill, a goal no skill reaches)
    is refused here once, so ``evaluate`` never turns bad input into a failure per scene."""
    from cip_tamp.scene.domain import load_domain
    from cip_tamp.tamp import SkillLibrary, load_planning_domain, plan_task
    from cip_tamp.tamp.scene_view import SceneView

    scene_domain = load_domain(domain_name)
    world = SceneView(scene_domain, scene_domain.sample_scene(seed))
    plan_task(load_planning_domain(domain_name), SkillLibrary.load(skills), world, goal)
