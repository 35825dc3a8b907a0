"""``cip-tamp train --task door --ablation cip_bc --episodes 50 --seed 0 --out runs/door-cip_bc-0``, or any
defined skill: ``cip-tamp train --domain kitchen --skill close_drawer [--definitions my_skills.yaml] ...``.

Trains one CIP policy with TD3 (+ BC and Q-filter when the ablation has demonstrations), evaluates
every ``--eval-every`` episodes, checkpoints atomically (``--resume`` continues a killed run exactly) and
saves the result as a skill in ``<out>/skill`` (and in ``--skill-out``, e.g. ``skills/open_door``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.cli.arg_types import domain_arg, narrow_type, non_negative_int
from cip_tamp.cli.outputs import output_folder
from cip_tamp.learning.cli_args import add_dataclass_arguments, dataclass_from_args
from cip_tamp.learning.trainer import TrainArgs, Trainer


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_dataclass_arguments(parser, TrainArgs)
    narrow_type(parser, "--seed", non_negative_int)
    narrow_type(parser, "--domain", domain_arg)
    parser.add_argument("--skill-out", default=None, help="also save the trained skill to this folder")


def run(args: argparse.Namespace) -> int:
    train_args = dataclass_from_args(TrainArgs, args)  # checks the skill's definition: a bad one writes nothing
    output_folder(args.out)  # before any episode: a bad --out must not cost the run
    if args.skill_out:
        output_folder(args.skill_out, "--skill-out")
    trainer = Trainer(train_args)
    state = trainer.train()
    if args.skill_out:
        trainer.save_skill(Path(args.skill_out))
    last = state.metrics[-1] if state.metrics else {}
    print(f"episodes {state.episode}  env steps {state.env_steps}  eval success {last.get('success_rate')}  "
          f"joint-limit rate {last.get('joint_limit_rate')}  wall {last.get('wall_time')} s  -> {trainer.out}")
    return 0
