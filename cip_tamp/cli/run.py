"""``cip-tamp run``: plan a PDDL goal over the skill library and execute it in PyBullet, zero-shot.

Prints the plan, one line per executed step, and where the report (``DIR/report.json``) and, with
``--record``, the recording (``DIR/run.gif``) went. Exit code 0 when the goal holds at the end, 1 when
the execution failed (the report says where and why), 2 for bad input. ``--goal`` repeated runs the
goals in order in one world, each planned from where the previous left it, into one report; the first
goal not reached stops the run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cip_tamp.cli.arg_types import non_negative_int
from cip_tamp.cli.goal_args import add_goal_arguments, check_goals, resolve_goals
from cip_tamp.cli.outputs import output_folder
from cip_tamp.cli.skill_args import load_library, tell_shadowed
from cip_tamp.tamp.executor import ExecutorConfig
from cip_tamp.tamp.goals import Goal
from cip_tamp.tamp.report import RunReport, SequenceReport, StepReport


def add_run_arguments(parser: argparse.ArgumentParser, out: str, seed: int = 0) -> None:
    parser.add_argument("--seed", type=non_negative_int, default=seed,
                        help=f"scene seed: object poses and sizes (default: {seed})")
    parser.add_argument("--out", type=Path, default=Path(out), help=f"output folder (default: {out})")
    parser.add_argument("--max-grasps", type=int, default=ExecutorConfig.max_grasps,
                        help=f"grasps the hand is sent to per step before replanning (default: {ExecutorConfig.max_grasps})")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet window")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_goal_arguments(parser)
    add_run_arguments(parser, "out/run")
    parser.add_argument("--record", action="store_true", help="write DIR/run.gif of the execution")


def _print_step(step: StepReport) -> None:
    status = "ok" if step.success else f"FAILED at {step.failure_text()}"
    tries = len(step.attempts)
    print(f"  {step.action:<28} {status}  ({tries} grasp{'s' * (tries != 1)}, plan {step.planning_s:.1f} s, "
          f"execute {step.execution_s:.1f} s)", file=sys.stderr, flush=True)


def execute(args: argparse.Namespace, domain: str, goals: list[Goal], record: bool) -> int:
    from cip_tamp.tamp.session import RunRequest, execute_goal

    output_folder(args.out)  # before the simulator starts: a bad --out must not cost the run
    library = load_library(args)
    check_goals(domain, goals, library, args.seed)  # every goal, before the first one runs
    tell_shadowed(library)
    first, *later = goals
    request = RunRequest(domain, first.text, first.formula, args.seed, library.folders, args.out, record,
                         args.gui, ExecutorConfig(max_grasps=args.max_grasps), tuple(later))
    print(f"# {domain}, seed {args.seed}: executing {request.goals_text}", file=sys.stderr, flush=True)
    report = execute_goal(request, _print_step, library, on_goal=lambda k, r: _print_goal(k, len(goals), r))
    if len(goals) > 1:
        print(_verdict(f"all {len(goals)} goals reached", "NOT all goals reached", report))
    print(f"report: {args.out / 'report.json'}" + (f", recording: {args.out / 'run.gif'}" if record else ""))
    return 0 if report.success else 1


def _print_goal(k: int, count: int, report: RunReport) -> None:
    """A goal's plan and outcome, as it finishes (headed by its number when the run has several)."""
    if count > 1:
        print(f"goal {k} of {count}: {report.goal}")
    if report.plan:
        print("plan:", *(f"  {line}" for line in report.plan), sep="\n")
    else:
        print("plan: empty, the goal already holds (0 steps)" if report.success else "plan: none")
    print(_verdict("goal reached", "goal NOT reached", report), flush=True)


def _verdict(reached: str, not_reached: str, report: RunReport | SequenceReport) -> str:
    times = f"{report.wall_time_s:.1f} s wall ({report.sim_time_s:.1f} s simulated)"
    return f"{reached} in {times}" if report.success else f"{not_reached} after {times}: {report.failure}"


def run(args: argparse.Namespace) -> int:
    domain, goals = resolve_goals(args)
    return execute(args, domain, goals, args.record)
