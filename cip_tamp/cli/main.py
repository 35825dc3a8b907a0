"""``cip-tamp``: one sub-command per user task; each lives in its own module and only parses and calls.

Errors the user can fix (bad input, refused files, failed plans) are :class:`CipTampError`s: they are
printed as one line on stderr and the process exits with code 2. Ctrl-C exits with 130.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from cip_tamp import __version__
from cip_tamp.cli import bench, demo, evaluate, grasps, info, plan, plot, run, skills, sweep, train
from cip_tamp.errors import CipTampError

Command = tuple[Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]]

COMMANDS: dict[str, tuple[str, Command]] = {
    "demo": ("the main job: open the drawer behind the closed door, headless, with a report and a GIF",
             (demo.add_arguments, demo.run)),
    "run": ("plan a PDDL goal and execute it in PyBullet, zero-shot", (run.add_arguments, run.run)),
    "evaluate": ("success rate of a goal over many randomised scenes", (evaluate.add_arguments, evaluate.run)),
    "info": ("list the robots and domains this installation knows", (info.add_arguments, info.run)),
    "bench": ("run a benchmark and print its figures", (bench.add_arguments, bench.run)),
    "grasps": ("draw a part's perceived, reachable grasps coloured by probability", (grasps.add_arguments, grasps.run)),
    "plan": ("plan a PDDL goal over the skill library and print the plan", (plan.add_arguments, plan.run)),
    "skills": ("list, show, validate or register skills", (skills.add_arguments, skills.run)),
    "train": ("train a CIP policy (TD3, BC + Q-filter) and save it as a skill", (train.add_arguments, train.run)),
    "plot": ("plot learning curves (success, joint-limit rate) of training runs", (plot.add_arguments, plot.run)),
    "sweep": ("run tasks x ablations x seeds on Ray and aggregate them", (sweep.add_arguments, sweep.run)),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cip-tamp", description="Task and motion planning over learned Composable Interaction Primitives (CIPs).")
    parser.add_argument("--version", action="version", version=f"cip-tamp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (summary, (add_arguments, run_command)) in COMMANDS.items():
        cmd = sub.add_parser(name, help=summary, description=summary)
        add_arguments(cmd)
        cmd.set_defaults(run=run_command)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except CipTampError as err:
        print(f"cip-tamp {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"cip-tamp {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
