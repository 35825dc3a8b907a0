"""The skill library options every command that uses skills shares: ``--skills DIR`` (repeatable) and
``--no-default-skills``, checked before any work, and the one notice per skill a higher library hides
(told once the command's input has passed its checks, so a refusal stays one line).

The libraries, lowest priority first: the shipped skills, the user's own (``$CIP_TAMP_SKILLS``, else
``$XDG_DATA_HOME/cip-tamp/skills``, else ``~/.local/share/cip-tamp/skills``), then each ``--skills DIR``
in the order given. A ``--skills`` folder that is not there is bad input (a typo must not silently plan
with the defaults alone); the user's folder may be missing (nothing registered yet).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from cip_tamp.errors import CipTampError

if TYPE_CHECKING:  # the library (and the skill file readers) only once the command runs
    from cip_tamp.tamp.library import SkillLibrary


def add_skills_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--skills", type=Path, action="append", default=[], metavar="DIR",
                        help="a skill library folder over the shipped skills and yours (repeatable: a later "
                             "one wins a name); default: the shipped skills, then $CIP_TAMP_SKILLS or "
                             "~/.local/share/cip-tamp/skills")
    parser.add_argument("--no-default-skills", action="store_true",
                        help="use only the --skills folders, not the shipped skills nor yours")


def skill_folders(args: argparse.Namespace, new_last: bool = False) -> tuple[Path, ...]:
    """The library folders the command uses, lowest priority first. ``new_last``: the last may not exist
    yet (``skills register`` creates the folder it writes into)."""
    given: list[Path] = args.skills
    for k, folder in enumerate(given):
        if folder.is_dir() or (new_last and k == len(given) - 1 and not folder.exists()):
            continue
        problem = "not a folder" if folder.exists() else "no such folder"
        raise CipTampError(f"--skills {folder}: {problem}; give a skill library folder (one folder per "
                           "skill, each with its skill.yaml)")
    if args.no_default_skills:
        return tuple(given)
    from cip_tamp.tamp.library import SkillLibrary

    return (*SkillLibrary.default_folders(), *given)


def load_library(args: argparse.Namespace, new_last: bool = False) -> SkillLibrary:
    """The stacked library of :func:`skill_folders` (the caller tells :func:`tell_shadowed`)."""
    from cip_tamp.tamp.library import SkillLibrary

    return SkillLibrary.layered(skill_folders(args, new_last))


def tell_shadowed(library: SkillLibrary, start: int = 0) -> None:
    """One notice line on stderr per skill hidden by a higher library (from the ``start``-th on)."""
    for hidden in library.shadowed[start:]:
        print(f"cip-tamp: {hidden.notice()}", file=sys.stderr)
