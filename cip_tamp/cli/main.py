"""``cip-tamp``: one sub-command per user task; each lives in its own module and only parses and calls.

Errors the user can fix (bad input, refused files, failed plans) are :class:`CipTampError`s: they are
printed as one line on stderr and the process exits with code 2. Ctrl-C exits with 130. Only the
chosen command's module is imported (``cip-tamp --help`` and ``cip-tamp info`` start in well under a
second; ``train`` pulls in torch only when it runs).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import typing

from cip_tamp import __version__
from cip_tamp.errors import CipTampError
from cip_tamp.schema import InvalidField, option_name

# name → (summary, module in cip_tamp.cli with add_arguments(parser) and run(args) -> int)
COMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("the main job: open the drawer behind the closed door, headless, with a report and a GIF", "demo"),
    "run": ("plan a PDDL goal and execute it in PyBullet, zero-shot", "run"),
    "evaluate": ("success rate of a goal over many randomised scenes", "evaluate"),
    "plan": ("plan a PDDL goal over the skill library and print the plan", "plan"),
    "skills": ("list, show, validate or register skills", "skills"),
    "train": ("train a CIP policy (TD3, BC + Q-filter) and save it as a skill", "train"),
    "plot": ("plot learning curves (success, joint-limit rate) of training runs", "plot"),
    "sweep": ("run tasks x ablations x seeds on Ray and aggregate them", "sweep"),
    "grasps": ("draw a part's perceived, reachable grasps coloured by probability", "grasps"),
    "bench": ("run a benchmark and print its figures", "bench"),
    "info": ("list the robots and domains this installation knows", "info"),
}


class OneLineErrors(argparse.ArgumentParser):
    """argparse, but a bad option is one line on stderr (exit 2) instead of the whole usage block;
    subcommand parsers inherit it, since ``add_subparsers`` builds them with the parent's class."""

    def error(self, message: str) -> typing.NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser(selected: str | None = None) -> argparse.ArgumentParser:
    """The parser; the full options of ``selected`` (every command's when None) are loaded."""
    parser = OneLineErrors(
        prog="cip-tamp", description="Task and motion planning over learned Composable Interaction Primitives.")
    parser.add_argument("--version", action="version", version=f"cip-tamp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (summary, module_name) in COMMANDS.items():
        cmd = sub.add_parser(name, help=summary, description=summary)
        if selected is None or name == selected:
            module = importlib.import_module(f"cip_tamp.cli.{module_name}")
            module.add_arguments(cmd)
            cmd.set_defaults(run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    selected = next((a for a in argv if not a.startswith("-")), "")
    args = build_parser(selected if selected in COMMANDS else "").parse_args(argv)
    try:
        return args.run(args)
    except CipTampError as err:
        print(f"cip-tamp {args.command}: error: {err}", file=sys.stderr)
        return 2
    except InvalidField as err:  # an option value a config dataclass refused (files name their own fields)
        print(f"cip-tamp {args.command}: error: {option_name(err.field)}: {err.problem}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"cip-tamp {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
