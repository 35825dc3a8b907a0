"""``cip-tamp demo``: the main job -- open the drawer behind the closed cabinet door, headless.

The same as ``cip-tamp run --domain kitchen --goal "(open drawer1)" --seed 1 --record --out out/demo``
with the skills shipped in ``skills/`` (or yours of the same name): the planner finds open_door then open_drawer and the executor
runs both, writing ``out/demo/report.json`` and ``out/demo/run.gif``. Seed 1 is a scene the shipped
skills solve; ``cip-tamp evaluate`` gives the success rate over many scenes (README, "Status").
"""

from __future__ import annotations

import argparse

from cip_tamp.cli.run import add_run_arguments, execute
from cip_tamp.cli.skill_args import add_skills_arguments
from cip_tamp.tamp.goals import Goal, parse_goal

DOMAIN, GOAL, SEED = "kitchen", "(open drawer1)", 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_run_arguments(parser, "out/demo", SEED)
    add_skills_arguments(parser)
    parser.add_argument("--no-record", action="store_true", help="skip the GIF (faster)")


def run(args: argparse.Namespace) -> int:
    return execute(args, DOMAIN, [Goal(GOAL, parse_goal(GOAL))], not args.no_record)
