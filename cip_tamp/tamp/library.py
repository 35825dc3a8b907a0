"""The skill library: the skills the planner may use, loaded from a folder and extended at run time.

Why skills are held as :class:`~cip_tamp.cip.interface.CIP` objects and not as paths: a user-written
skill (a scripted push) lives only in Python and is registered the same way as one loaded from disk.
:meth:`SkillLibrary.install` copies a verified skill folder into the library folder atomically, so the
folder only ever holds skills that loaded cleanly.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

from cip_tamp.atomic import atomic_dir
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.skill_file import SKILL_YAML, Skill, SkillFileError, load_skill
from cip_tamp.errors import CipTampError, UnknownNameError
from cip_tamp.paths import data_dir


class DuplicateSkillError(CipTampError):
    """A skill name that is already registered (pass ``replace=True`` to swap it)."""


class SkillLibrary:
    """Skills by name. ``folder`` (if given) is where :meth:`install` puts skill folders."""

    def __init__(self, skills: list[CIP] | tuple[CIP, ...] = (), folder: Path | None = None) -> None:
        self.folder = folder
        self._skills: dict[str, CIP] = {}
        for skill in skills:
            self.register(skill)

    @classmethod
    def load(cls, folder: Path | str | None = None) -> SkillLibrary:
        """Every ``<folder>/*/skill.yaml`` (default: the data folder's ``skills/``), each fully verified."""
        folder = Path(folder) if folder is not None else data_dir("skills")
        if folder.exists() and not folder.is_dir():
            raise SkillFileError(folder, "not a folder of skills")
        paths = sorted(p.parent for p in folder.glob(f"*/{SKILL_YAML}")) if folder.is_dir() else []
        return cls([load_skill(p) for p in paths], folder)

    def register(self, skill: CIP | Path | str, replace: bool = False) -> CIP:
        """Add a skill object, or load one from a skill folder path; returns it."""
        if isinstance(skill, (str, Path)):
            skill = load_skill(skill)
        if not isinstance(skill, CIP):
            raise TypeError(f"{type(skill).__name__} is not a CIP (needs spec, policy, initiation, success)")
        name = skill.spec.name
        if name in self._skills and not replace:
            raise DuplicateSkillError(f"skill '{name}' is already registered; pass replace=True to swap it")
        self._skills[name] = skill
        return skill

    def install(self, path: Path | str, replace: bool = False) -> Skill:
        """Verify the skill folder at ``path``, copy it into :attr:`folder` and register it."""
        if self.folder is None:
            raise CipTampError("this library has no folder to install into; create it with SkillLibrary.load()")
        skill = load_skill(path)
        name = skill.spec.name
        if name in self._skills and not replace:
            raise DuplicateSkillError(f"skill '{name}' is already registered; pass replace=True to swap it")
        with atomic_dir(self.folder / name, overwrite=replace) as tmp:
            shutil.copytree(path, tmp, dirs_exist_ok=True)
        installed = load_skill(self.folder / name)
        return self.register(installed, replace=True)

    def get(self, name: str) -> CIP:
        if name not in self._skills:
            raise UnknownNameError("skill", name, self.names())
        return self._skills[name]

    def remove(self, name: str) -> CIP:
        """Forget a skill (its files, if any, stay on disk)."""
        skill = self.get(name)
        del self._skills[name]
        return skill

    def names(self) -> list[str]:
        return sorted(self._skills)

    def __iter__(self) -> Iterator[CIP]:
        return iter(self._skills[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._skills)

    def __contains__(self, name: object) -> bool:
        return name in self._skills
