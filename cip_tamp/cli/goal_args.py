"""The goal options shared by ``plan``, ``run``, ``demo`` and ``evaluate``: a domain and PDDL goals.

``--goal`` may be repeated where goals run in sequence (``run``, ``evaluate``); every goal is parsed and
checked before the first one runs, so a bad goal 2 never costs the execution of goal 1.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from cip_tamp.cli.arg_types import domain_arg
from cip_tamp.cli.skill_args import add_skills_arguments
from cip_tamp.errors import CipTampError
from cip_tamp.pddl import Formula
from cip_tamp.tamp.goals import Goal, GoalError, parse_goal, read_problem_file

if TYPE_CHECKING:  # the planner is imported only once a goal has parsed
    from cip_tamp.tamp.library import SkillLibrary
    from cip_tamp.tamp.planner import Plan


def add_goal_arguments(parser: argparse.ArgumentParser, required: bool = True) -> None:
    parser.add_argument("--domain", type=domain_arg,
                        help="a shipped domain's name, or a domain folder you made (a path, e.g. "
                             "./my_kitchen); default: the problem file's")
    goal = parser.add_mutually_exclusive_group(required=required)
    goal.add_argument("--goal", action="append",
                      help='PDDL goal, e.g. "(open drawer1)" or "(and (open door1) (open drawer1))"; '
                           "run and evaluate take it repeated: the goals in order, in one world")
    goal.add_argument("--problem", type=Path, help="PDDL problem file with (:domain ...) and (:goal ...)")
    add_skills_arguments(parser)


def resolve_goals(args: argparse.Namespace) -> tuple[str, list[Goal]]:
    """(domain name, parsed goals in order) from ``--domain`` with ``--goal``s or ``--problem``."""
    if args.problem is not None:
        domain_name, goal = read_problem_file(args.problem)
        if args.domain is not None and domain_name not in (args.domain, Path(args.domain).name):
            raise GoalError(f"{args.problem}: is for domain '{domain_name}', not '{args.domain}'")
        return args.domain or domain_name, [Goal(str(args.problem), goal)]
    if args.domain is None:
        raise GoalError("--domain is required with --goal")
    return args.domain, [_parsed(k, text, len(args.goal)) for k, text in enumerate(args.goal, 1)]


def _parsed(k: int, text: str, count: int) -> Goal:
    try:
        return Goal(text, parse_goal(text))
    except GoalError as err:
        raise _numbered(err, k, text, count) from None


def resolve_goal(args: argparse.Namespace) -> tuple[str, str, Formula]:
    """(domain name, goal text, parsed goal) for a command that takes one goal (``plan``)."""
    domain_name, goals = resolve_goals(args)
    if len(goals) > 1:
        raise GoalError(f"--goal: give one --goal here (got {len(goals)}); `cip-tamp run` and `cip-tamp "
                        "evaluate` execute several in sequence")
    return domain_name, goals[0].text, goals[0].formula


def plan_in_reset_scene(domain_name: str, goal: Formula, library: SkillLibrary, seed: int,
                        profile: Path | None = None) -> Plan:
    """Plan ``goal`` in the scene of ``seed`` as a reset world holds it, without a simulator (``plan``).
    As a check it refuses what a run would refuse up front (an unknown or broken domain, a missing or
    tampered skill, a goal no skill reaches), once, so ``evaluate`` never turns bad input into a failure
    per scene."""
    from cip_tamp.scene.domain import load_domain
    from cip_tamp.tamp import load_planning_domain, load_task_profile, plan_task
    from cip_tamp.tamp.scene_view import SceneView

    scene_domain = load_domain(domain_name)
    world = SceneView(scene_domain, scene_domain.sample_scene(seed))
    return plan_task(load_planning_domain(domain_name), library, world, goal,
                     load_task_profile(profile))


def check_goals(domain_name: str, goals: list[Goal], library: SkillLibrary, seed: int) -> None:
    """:func:`plan_in_reset_scene` for each goal, each from the reset scene. Sound for a later goal too: every world
    a run gets to was reached from the reset scene by the registered skills, so a goal they cannot reach
    from there they cannot reach after goal 1 either. (The converse need not hold: a goal reachable from
    the reset scene may be out of reach after goal 1; the run then stops at it and names it.)"""
    for k, goal in enumerate(goals, 1):
        try:
            plan_in_reset_scene(domain_name, goal.formula, library, seed)
        except CipTampError as err:
            raise _numbered(err, k, goal.text, len(goals)) from None


def _numbered(err: CipTampError, k: int, text: str, count: int) -> CipTampError:
    """The error as it is for a single goal; with several goals, prefixed with which goal it is about."""
    return err if count == 1 else GoalError(f"goal {k} {text}: {err}")
