"""``cip-tamp evaluate``: a goal over N randomised scenes (seeds S, S+1, ...): success rate and the
failure reasons tallied; ``--goal`` repeated: the goals in sequence in each scene, a success when all
hold. ``--json`` prints one JSON object; ``--ray`` runs the scenes in parallel.

Bad input (the domain, the skills, the goal) exits 2 before the first scene; ``--min-success`` makes a
measured rate below it exit 1, so a script can fail on it."""

from __future__ import annotations

import argparse
import json
import sys

from cip_tamp.cli.arg_types import non_negative_int, positive_int, rate
from cip_tamp.cli.goal_args import add_goal_arguments, check_goals, resolve_goals
from cip_tamp.cli.skill_args import load_library, tell_shadowed
from cip_tamp.tamp.executor import ExecutorConfig


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_goal_arguments(parser)
    parser.add_argument("--scenes", type=positive_int, default=50, help="number of scenes (default: 50)")
    parser.add_argument("--seed", type=non_negative_int, default=0, help="first scene seed (default: 0)")
    parser.add_argument("--max-grasps", type=int, default=ExecutorConfig.max_grasps,
                        help=f"grasps the hand is sent to per step before replanning (default: {ExecutorConfig.max_grasps})")
    parser.add_argument("--ray", action="store_true", help="run the scenes in parallel on Ray")
    parser.add_argument("--address", help="Ray cluster address (default: a local Ray)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--min-success", type=rate, metavar="RATE",
                        help="exit 1 when the success rate is below RATE (0 to 1; default: always exit 0)")


def run(args: argparse.Namespace) -> int:
    from cip_tamp.tamp.evaluation import evaluate_goal
    from cip_tamp.tamp.session import RunRequest

    domain, goals = resolve_goals(args)
    config = ExecutorConfig(max_grasps=args.max_grasps)
    library = load_library(args)  # each scene loads it again from its folders (also on Ray), quietly
    check_goals(domain, goals, library, args.seed)
    tell_shadowed(library)
    first, *later = goals
    request = RunRequest(domain, first.text, first.formula, args.seed, library.folders, config=config,
                         later_goals=tuple(later))
    result = evaluate_goal(request, args.scenes, args.address, args.ray or args.address is not None,
                      progress=not args.json)
    if args.json:
        print(json.dumps(result))
        return _verdict(result["success_rate"], args.min_success)
    print(f"{domain}: {request.goals_text} over {args.scenes} scenes from seed {args.seed}")
    print(f"  success rate {result['success_rate']:.0%}; runs with unexpected contacts "
          f"{result['runs_with_unexpected_contacts']}; median {result['median_wall_s']:.1f} s per scene")
    for reason, count in result["failures"].items():
        print(f"  {count:>3} x {reason}")
    return _verdict(result["success_rate"], args.min_success)


def _verdict(success_rate: float, min_success: float | None) -> int:
    """The exit code: 1 when a --min-success was given and the measured rate is below it."""
    if min_success is None or success_rate >= min_success:
        return 0
    print(f"cip-tamp evaluate: success rate {success_rate:g} is below --min-success {min_success:g}",
          file=sys.stderr)
    return 1
