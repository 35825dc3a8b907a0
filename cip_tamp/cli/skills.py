"""``cip-tamp skills list | show NAME | validate PATH | register PATH``: the skill library on disk."""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.cip import CIP, load_skill
from cip_tamp.paths import data_dir
from cip_tamp.tamp import SkillLibrary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--skills", type=Path, help="skill library folder (default: the data folder's skills/)")
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    sub.add_parser("list", help="one line per registered skill")
    sub.add_parser("show", help="a skill's PDDL action, success test, spaces and files").add_argument("name")
    sub.add_parser("validate", help="load and verify a skill folder without registering it").add_argument(
        "path", type=Path)
    register = sub.add_parser("register", help="verify a skill folder and copy it into the library")
    register.add_argument("path", type=Path)
    register.add_argument("--replace", action="store_true", help="replace a registered skill of the same name")


def _summary(skill: CIP) -> str:
    spec = skill.spec
    params = " ".join(f"?{p} - {t}" for p, t in spec.pddl.parameters.items())
    weights = f"{len(spec.files.policy.tensors)} tensors" if spec.files.policy else "no weights"
    return f"{spec.name:<20} v{spec.version:<3} {spec.object_type:<10} ({params})  {weights}"


def _show(skill: CIP) -> None:
    spec = skill.spec
    print(f"{spec.name} v{spec.version}: {spec.description or '(no description)'}")
    print(f"object type: {spec.object_type}")
    print(spec.pddl.to_pddl(spec.name))
    print(f"success:     ?{spec.success.object} {spec.success.joint}")
    print(f"observation: {spec.observation.dim} ({', '.join(spec.observation.names)})")
    print(f"action:      {spec.action.dim} ({', '.join(spec.action.names)})")
    for role, entry in (("policy", spec.files.policy), ("initiation", spec.files.initiation)):
        if entry is not None:
            print(f"{role + ':':<12} {entry.path}  sha256 {entry.sha256[:16]}...")


def run(args: argparse.Namespace) -> int:
    if args.action == "validate":
        skill = load_skill(args.path)
        print(f"ok: {_summary(skill)}")
        return 0
    library = SkillLibrary.load(args.skills or data_dir("skills"))
    if args.action == "list":
        for skill in library:
            print(_summary(skill))
        if not len(library):
            print(f"(no skills in {library.folder})")
    elif args.action == "show":
        _show(library.get(args.name))
    else:
        skill = library.install(args.path, replace=args.replace)
        print(f"registered {skill.spec.name} v{skill.spec.version} in {library.folder}")
    return 0
