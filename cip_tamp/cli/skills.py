"""``cip-tamp skills list [--json] | show NAME | validate PATH | register PATH``: the libraries on disk.

``list`` shows every skill of every library with the folder it comes from, the hidden ones too (marked
shadowed); ``register`` writes into the highest library: the user's own unless ``--skills DIR`` names
another, so a pip-installed cip-tamp never writes into its own package."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from cip_tamp.cip import CIP, SkillSpec
from cip_tamp.cip.skill_file import verify_skill
from cip_tamp.cli.skill_args import add_skills_arguments, load_library, skill_folders, tell_shadowed
from cip_tamp.errors import CipTampError
from cip_tamp.tamp import DuplicateSkillError, SkillLibrary


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_skills_arguments(parser)
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    listing = sub.add_parser("list", help="one line per registered skill")
    listing.add_argument("--json", action="store_true", help="print one JSON array of the skills instead")
    sub.add_parser("show", help="a skill's PDDL action, success test, spaces and files").add_argument("name")
    sub.add_parser("validate", help="load and verify a skill folder without registering it").add_argument(
        "path", type=Path)
    register = sub.add_parser("register", help="verify a skill folder and copy skill.yaml and the files it "
                                               "lists into your library, or the last --skills DIR (symlinks "
                                               "and files over CIP_TAMP_MAX_SKILL_FILE_MB, default 512, "
                                               "are refused)")
    register.add_argument("path", type=Path)
    register.add_argument("--replace", action="store_true",
                          help="replace a registered skill of the same name")


def _summary(spec: SkillSpec) -> str:
    params = " ".join(f"?{p} - {t}" for p, t in spec.pddl.parameters.items())
    weights = f"{len(spec.files.policy.tensors)} tensors" if spec.files.policy else "no weights"
    return f"{spec.name:<20} v{spec.version:<3} {spec.object_type:<10} ({params})  {weights}"


def _root(skill: CIP) -> str | None:
    root = getattr(skill, "root", None)
    return str(root) if root is not None else None


def _row(skill: CIP, shadowed_by: CIP | None = None) -> dict[str, Any]:
    """What ``list --json`` says of a skill: what its line says, as fields (``shadowed_by``: the skill
    folder of the one that hides it)."""
    spec = skill.spec
    policy = spec.files.policy
    return {"name": spec.name, "version": spec.version, "object_type": spec.object_type,
            "parameters": dict(spec.pddl.parameters), "tensors": len(policy.tensors) if policy else 0,
            "policy": policy.path if policy else None, "path": _root(skill),
            "shadowed_by": _root(shadowed_by) if shadowed_by is not None else None}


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


def _entries(library: SkillLibrary) -> list[tuple[CIP, Path | None, CIP | None]]:
    """(skill, its library folder, the skill hiding it) by name, the one in use first, then those it hides
    from the highest library down."""
    used = [(skill, _folder(skill), None) for skill in library]
    hidden = [(h.skill, h.folder, library.get(h.skill.spec.name)) for h in reversed(library.shadowed)]
    return sorted(used + hidden, key=lambda entry: entry[0].spec.name)  # stable: used first


def _folder(skill: CIP) -> Path | None:
    root = getattr(skill, "root", None)
    return root.parent if root is not None else None


def _list(library: SkillLibrary, as_json: bool) -> None:
    entries = _entries(library)
    if as_json:
        print(json.dumps([_row(skill, by) for skill, _, by in entries], indent=1))
        return
    for skill, folder, by in entries:
        hidden = f"  (shadowed by {_folder(by)})" if by is not None else ""
        print(f"{_summary(skill.spec)}  {folder}{hidden}")
    if not entries:
        print(f"(no skills in {', '.join(map(str, library.folders)) or 'no library folder'})")


def _register(args: argparse.Namespace) -> None:
    library = SkillLibrary.layered(skill_folders(args, new_last=True))  # tells only what this register hides
    if library.folder is None:
        raise CipTampError("register: no library to write into; give --skills DIR or drop --no-default-skills")
    known = len(library.shadowed)
    try:
        skill = library.install(args.path, replace=args.replace)
    except DuplicateSkillError as err:
        raise err.with_remedy("pass --replace to swap it") from None
    print(f"registered {skill.spec.name} v{skill.spec.version} in {library.folder}")
    tell_shadowed(library, known)


def run(args: argparse.Namespace) -> int:
    if args.action == "validate":
        print(f"ok: {_summary(verify_skill(args.path))}")
    elif args.action == "register":
        _register(args)
    else:
        library = load_library(args)
        shown = library.get(args.name) if args.action == "show" else None  # an unknown name: one line
        tell_shadowed(library)
        if shown is not None:
            _show(shown)
        else:
            _list(library, args.json)
    return 0
