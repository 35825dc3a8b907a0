"""``cip-tamp sweep --tasks door drawer --seeds 3 --out runs/sweep``: tasks × ablations × seeds on Ray.

Local by default (``--parallel`` runs at once), ``--address`` for a cluster. Re-running the same command
skips finished runs and resumes started ones, then writes ``summary.csv`` and ``curves.png`` in ``--out``.
"""

from __future__ import annotations

import argparse

from cip_tamp.cli.outputs import output_folder
from cip_tamp.learning.cli_args import add_dataclass_arguments, dataclass_from_args
from cip_tamp.learning.sweep import SweepArgs, plan, run_sweep


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_dataclass_arguments(parser, SweepArgs)
    parser.add_argument("--dry-run", action="store_true", help="list the runs still to do and stop")


def run(args: argparse.Namespace) -> int:
    output_folder(args.out)  # before Ray starts: the runs and the summary must have somewhere to go
    sweep = dataclass_from_args(SweepArgs, args)
    if args.dry_run:
        for a in plan(sweep):
            print(f"{'resume' if a.resume else 'start '} {a.out}")
        return 0
    summary = run_sweep(sweep)
    print(summary.read_text(), end="")
    return 0
