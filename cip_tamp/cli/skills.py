"""``cip-tamp skills list [--json] | show NAME | validate PATH | register PATH``: the library on disk."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from cip_tamp.cip import CIP, SkillSpec
from cip_tamp.cip.skill_file import verify_skill
from cip_tamp.paths import data_dir
from cip_tamp.tamp import DuplicateSkillError, SkillLibrary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--skills", type=Path,
                        help="skill library folder (default: the data folder's skills/)")
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    listing = sub.add_parser("list", help="one line per registered skill")
    listing.add_argument("--json", action="store_true", help="print one JSON array of the skills instead")
    sub.add_parser("show", help="a skill's PDDL action, success test, spaces and files").add_argument("name")
    sub.add_parser("validate", help="load and verify a skill folder without registering it").add_argument(
        "path", type=Path)
    register = sub.add_parser("register", help="verify a skill folder and copy skill.yaml and the files it "
                                               "lists into the library (symlinks and files over "
                                               "CIP_TAMP_MAX_SKILL_FILE_MB, default 512, are refused)")
    register.add_argument("path", type=Path)
    register.add_argument("--replace", action="store_true",
                          help="replace a registered skill of the same name")


def _summary(spec: SkillSpec) -> str:
    params = " ".join(f"?{p} - {t}" for p, t in spec.pddl.parameters.items())
    weights = f"{len(spec.files.policy.tensors)} tensors" if spec.files.policy else "no weights"
    return f"{spec.name:<20} v{spec.version:<3} {spec.object_type:<10} ({params})  {weights}"


def _row(skill: CIP) -> dict[str, Any]:
    """What ``list --json`` says of a skill: what the one-line summary says, as fields."""
    spec, root = skill.spec, getattr(skill, "root", None)
    policy = spec.files.policy
    return {"name": spec.name, "version": spec.version, "object_type": spec.object_type,
            "parameters": dict(spec.pddl.parameters), "tensors": len(policy.tensors) if policy else 0,
            "policy": policy.path if policy else None, "path": str(root) if root is not None else None}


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


def _list(library: SkillLibrary, as_json: bool) -> None:
    if as_json:
        print(json.dumps([_row(skill) for skill in library], indent=1))
        return
    for skill in library:
        print(_summary(skill.spec))
    if not len(library):
        print(f"(no skills in {library.folder})")


def run(args: argparse.Namespace) -> int:
    if args.action == "validate":
        print(f"ok: {_summary(verify_skill(args.path))}")
        return 0
    library = SkillLibrary.load(args.skills or data_dir("skills"))
    if args.action == "list":
        _list(library, args.json)
    elif args.action == "show":
        _show(library.get(args.name))
    else:
        try:
            skill = library.install(args.path, replace=args.replace)
        except DuplicateSkillError as err:
            raise err.with_remedy("pass --replace to swap it") from None
        print(f"registered {skill.spec.name} v{skill.spec.version} in {library.folder}")
    return 0
