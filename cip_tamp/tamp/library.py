"""The skill library: the skills the planner may use, loaded from folders and extended at run time.

Why skills are held as :class:`~cip_tamp.cip.interface.CIP` objects and not as paths: a user-written
skill (a scripted push) lives only in Python and is registered the same way as one loaded from disk.
:meth:`SkillLibrary.install` copies a verified skill (``skill.yaml`` and the files it lists, no symlinks)
into the library folder atomically, so the folder only ever holds skills that loaded cleanly.

Why folders stack (:meth:`SkillLibrary.layered`): the shipped skills sit inside the installed package,
which a user must not write, so the user's own skills live in a folder of their own
(:func:`~cip_tamp.paths.user_skills_dir`) and further folders may be named; a skill of a higher folder
hides one of the same name below it (a retrained ``open_door`` over the shipped one), and says so.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Iterable, Iterator
from pathlib import Path

from cip_tamp.atomic import atomic_dir
from cip_tamp.cip.file_check import FileLimits
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.skill_file import (
    SKILL_YAML,
    Skill,
    SkillFileError,
    copy_skill_files,
    load_skill,
    read_spec,
    verify_skill,
)
from cip_tamp.errors import CipTampError, UnknownNameError
from cip_tamp.paths import data_dir, user_skills_dir


class DuplicateSkillError(CipTampError):
    """A skill name already taken, in this library or in its folder; the message says how to swap it."""

    def __init__(self, name: str, situation: str, remedy: str = "pass replace=True to swap it") -> None:
        self.name, self.situation = name, situation
        super().__init__(f"skill '{name}' {situation}; {remedy}")

    def with_remedy(self, remedy: str) -> DuplicateSkillError:
        """The same refusal in the caller's words (the CLI's option is ``--replace``)."""
        return DuplicateSkillError(self.name, self.situation, remedy)


class NotThatSkillError(CipTampError):
    """The library folder has an entry of the skill's name that is not that skill (it is kept)."""

    def __init__(self, target: Path, name: str, why: str) -> None:
        self.target, self.name, self.why = target, name, why
        super().__init__(f"{target} exists and is not the skill '{name}' ({why}); only a skill folder of the "
                         f"same skill is ever replaced -- refused; rename the skill or move that folder away")


def _check_replaceable(target: Path, name: str) -> None:
    """Only a folder holding skill ``name`` itself may be replaced: ``skills/paper/`` is a sub-library
    of four skills, and a skill that happens to be called ``paper`` must not delete it."""
    if target.is_symlink() or not target.is_dir():
        why = "a symlink" if target.is_symlink() else "not a folder"
    elif not (target / SKILL_YAML).is_file():
        why = f"no {SKILL_YAML} in it"
    else:
        try:
            found = read_spec(target).name
        except CipTampError as err:
            why = f"its {SKILL_YAML} is unreadable: {err}"
        else:
            if found == name:
                return
            why = f"its {SKILL_YAML} is skill '{found}'"
    raise NotThatSkillError(target, name, why)


@dataclasses.dataclass(frozen=True)
class Shadowed:
    """A skill hidden by one of its name in a higher library folder: kept to be listed and told."""

    skill: CIP
    folder: Path  # the library folder it is in
    by: Path  # the library folder whose skill of that name the library uses

    def notice(self) -> str:
        which = "the shipped one" if _same_folder(self.folder, data_dir("skills")) else "the one"
        return f"skill {self.skill.spec.name} from {self.by} overrides {which} in {self.folder}"


def _same_folder(a: Path, b: Path) -> bool:
    return a.resolve() == b.resolve()


def _distinct(folders: Iterable[Path | str]) -> list[Path]:
    """The folders in order, each once at its last (highest) place: naming the shipped folder with
    ``--skills`` puts it on top instead of loading it twice."""
    kept: list[Path] = []
    for folder in reversed([Path(f) for f in folders]):
        if not any(_same_folder(folder, k) for k in kept):
            kept.append(folder)
    return kept[::-1]


class SkillLibrary:
    """Skills by name. ``folders`` are the library folders it was loaded from, lowest priority first;
    ``folder`` (the last, if any) is where :meth:`install` puts skill folders."""

    def __init__(self, skills: list[CIP] | tuple[CIP, ...] = (), folder: Path | None = None) -> None:
        self.folder = folder
        self.folders: tuple[Path, ...] = () if folder is None else (folder,)
        self._skills: dict[str, CIP] = {}
        self._origin: dict[str, Path] = {}  # name -> the library folder it was loaded from or installed into
        self._hidden: list[tuple[CIP, Path]] = []
        for skill in skills:
            self.register(skill)
        if folder is not None:
            self._origin.update(dict.fromkeys(self._skills, folder))

    @staticmethod
    def default_folders() -> tuple[Path, Path]:
        """The shipped skills (the data folder's ``skills/``), then the user's (:func:`user_skills_dir`)."""
        return data_dir("skills"), user_skills_dir()

    @classmethod
    def load(cls, folder: Path | str | None = None) -> SkillLibrary:
        """Every ``<folder>/*/skill.yaml``, each fully verified (a missing folder is empty); with no
        folder, :meth:`layered` over :meth:`default_folders`: the shipped skills under the user's."""
        if folder is None:
            return cls.layered(cls.default_folders())
        folder = Path(folder)
        if folder.exists() and not folder.is_dir():
            raise SkillFileError(folder, "not a folder of skills")
        # ``.name.*.tmp`` folders are installs in progress (atomic_dir); they are whole only once renamed.
        paths = sorted(p.parent for p in folder.glob(f"[!.]*/{SKILL_YAML}")) if folder.is_dir() else []
        return cls([load_skill(p) for p in paths], folder)

    @classmethod
    def layered(cls, folders: Iterable[Path | str]) -> SkillLibrary:
        """The skills of several library folders, lowest priority first: a skill hides those of its name
        in earlier folders (:attr:`shadowed`); :meth:`install` writes into the last folder. A folder named
        twice counts at its last place; two skills of one name in one folder are an error (:meth:`load`)."""
        stack = _distinct(folders)
        library = cls(folder=stack[-1] if stack else None)
        library.folders = tuple(stack)
        for folder in stack:
            for skill in cls.load(folder):
                library._stack(skill, folder)
        return library

    def _stack(self, skill: CIP, folder: Path) -> None:
        """Add ``skill`` of library ``folder`` over any of its name (which is then hidden, not lost)."""
        name = skill.spec.name
        if name in self._skills and name in self._origin:
            self._hidden.append((self._skills[name], self._origin[name]))
        self._skills[name], self._origin[name] = skill, folder

    @property
    def shadowed(self) -> tuple[Shadowed, ...]:
        """The skills hidden by one of the same name in a higher folder, in the order they were hidden."""
        return tuple(Shadowed(skill, folder, self._origin[skill.spec.name]) for skill, folder in self._hidden
                     if skill.spec.name in self._origin)

    def register(self, skill: CIP | Path | str, replace: bool = False) -> CIP:
        """Add a skill object, or load one from a skill folder path; returns it."""
        if isinstance(skill, (str, Path)):
            skill = load_skill(skill)
        if not isinstance(skill, CIP):
            raise TypeError(f"{type(skill).__name__} is not a CIP (needs spec, policy, initiation)")
        name = skill.spec.name
        if name in self._skills and not replace:
            raise DuplicateSkillError(name, "is already registered")
        self._skills[name] = skill
        self._origin.pop(name, None)
        return skill

    def install(self, path: Path | str, replace: bool = False, limits: FileLimits | None = None) -> Skill:
        """Verify the skill folder at ``path``, copy ``skill.yaml`` and its listed files into
        :attr:`folder` and register it. The copy is verified again before it is renamed into place;
        two installs of one name race safely (the loser gets a :class:`DuplicateSkillError`)."""
        if self.folder is None:
            raise CipTampError("this library has no folder to install into; create it with SkillLibrary.load()")
        source, limits = Path(path), limits or FileLimits.from_env()
        spec = verify_skill(source, limits)
        name, target = spec.name, self.folder / spec.name
        below = self._origin.get(name) not in (None, self.folder)  # a lower folder's: hidden, not replaced
        if name in self._skills and not replace and not below:
            raise DuplicateSkillError(name, "is already registered")
        if target.exists() or target.is_symlink():
            _check_replaceable(target, name)
            if not replace:
                raise DuplicateSkillError(name, f"already exists in {self.folder}")
        try:
            keep_others = functools.partial(_check_replaceable, name=name)  # runs under the folder's lock
            with atomic_dir(target, overwrite=replace, check_existing=keep_others) as tmp:
                copy_skill_files(source, tmp, spec)
                skill = load_skill(tmp, limits)
        except FileExistsError:
            raise DuplicateSkillError(name, f"was just registered in {self.folder} by another register") \
                from None
        installed = dataclasses.replace(skill, root=target)
        if name in self._skills and not below:
            self.remove(name)
        self._stack(installed, self.folder)
        return installed

    def get(self, name: str) -> CIP:
        if name not in self._skills:
            raise UnknownNameError("skill", name, self.names())
        return self._skills[name]

    def remove(self, name: str) -> CIP:
        """Forget a skill (its files, if any, stay on disk; a skill it hid stays hidden)."""
        skill = self.get(name)
        del self._skills[name]
        self._origin.pop(name, None)
        return skill

    def names(self) -> list[str]:
        return sorted(self._skills)

    def __iter__(self) -> Iterator[CIP]:
        return iter(self._skills[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._skills)

    def __contains__(self, name: object) -> bool:
        return name in self._skills
