"""Domains: ``domains/<name>/scene.yaml`` loaded into typed specs, and scenes sampled from them by seed.

A scene file may ``extends: <domain>`` another (its top-level keys replace the base's; ``add_objects``
appends to its objects), so a family that differs only in, say, its ``initial`` state, or a user's domain
that puts a lever beside the kitchen's cabinet, reuses the base's objects without a copy. A domain is a
shipped name or a folder the user made (:func:`domain_dir`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from cip_tamp.errors import CipTampError, ConfigError, UnknownNameError
from cip_tamp.paths import data_dir, domain_folder, is_domain_path
from cip_tamp.scene.articulation import Articulation, Part, pose
from cip_tamp.scene.cabinet import CabinetSpec, build_cabinet
from cip_tamp.scene.mechanisms import LeverSpec, SlideSpec, build_lever, build_slide
from cip_tamp.scene.params import Value, check_value, hi, resolve, value
from cip_tamp.schema import from_dict, read_yaml, require


@dataclass(frozen=True)
class PoseSpec:
    """Object frame in the world (robot base at the origin, looking along +x)."""

    x: Value
    y: Value
    z: Value = 0.0
    yaw_deg: Value = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "z", "yaw_deg"):
            check_value(getattr(self, name), name, minimum=None)

    def se3(self) -> pin.SE3:
        return pose((value(self.x), value(self.y), value(self.z)), (0.0, 0.0, math.radians(value(self.yaw_deg))))


_BUILDERS = {"cabinet": build_cabinet, "slide": build_slide, "lever": build_lever}


@dataclass(frozen=True)
class ObjectSpec:
    """One object: a name, a pose (range) and exactly one of the object kinds."""

    name: str
    pose: PoseSpec
    cabinet: CabinetSpec | None = None
    slide: SlideSpec | None = None
    lever: LeverSpec | None = None

    def __post_init__(self) -> None:
        kinds = [k for k in _BUILDERS if getattr(self, k) is not None]
        require(len(kinds) == 1, "cabinet", f"expected exactly one of {sorted(_BUILDERS)}, got {kinds or 'none'}")

    @property
    def kind(self) -> str:
        return next(k for k in _BUILDERS if getattr(self, k) is not None)

    def sample(self, rng: np.random.Generator) -> SceneObject:
        concrete = resolve(self, rng)
        articulation = _BUILDERS[self.kind](self.name, getattr(concrete, self.kind))
        return SceneObject(self.name, articulation, concrete.pose.se3())


@dataclass(frozen=True)
class SceneObject:
    name: str
    articulation: Articulation
    X_WO: pin.SE3

    def link_poses(self, q: dict[str, float] | None = None) -> dict[str, pin.SE3]:
        """World pose of every link of this object for object joint positions ``q``."""
        return self.articulation.link_poses(q, self.X_WO)


@dataclass(frozen=True)
class Scene:
    """One concrete draw of a domain: what the world loads and the motion planner models."""

    domain: str
    seed: int
    objects: tuple[SceneObject, ...]
    initial: Mapping[str, float] = field(default_factory=dict)  # part → fraction of travel at reset

    def initial_positions(self) -> dict[str, float]:
        """Joint position of every part the scene starts away from closed (the others start closed)."""
        out = {}
        for name, fraction in self.initial.items():
            _, part = self.part(name)
            out[name] = part.closed + fraction * (part.open - part.closed)
        return out

    def object(self, name: str) -> SceneObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise UnknownNameError("object", name, [o.name for o in self.objects])

    @property
    def parts(self) -> dict[str, tuple[SceneObject, Part]]:
        return {p.name: (o, p) for o in self.objects for p in o.articulation.parts}

    def part(self, name: str) -> tuple[SceneObject, Part]:
        """The object holding part ``name`` (e.g. ``drawer1``) and the part."""
        parts = self.parts
        if name not in parts:
            raise UnknownNameError("part", name, list(parts))
        return parts[name]


@dataclass(frozen=True)
class Domain:
    name: str
    objects: tuple[ObjectSpec, ...]
    description: str = ""
    robot: str = "panda"
    # Part name → initial joint position as a fraction of its travel (0 closed, 1 open), or a [low, high]
    # range drawn per seed. Why a fraction, not degrees or metres: doors and drawers differ in size and
    # range, and the predicates (open, closed) threshold the same fraction. Parts not named start closed.
    initial: dict[str, Value] = field(default_factory=dict)
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        require(len(self.objects) >= 1, "objects", "expected at least one object")
        parts = [n for o in self.objects for n in getattr(o, o.kind).part_names()]
        names = [o.name for o in self.objects] + parts
        dup = sorted({n for n in names if names.count(n) > 1})
        require(not dup, "objects", f"object and part names must be unique; repeated: {dup}")
        for name, fraction in self.initial.items():
            require(name in parts, f"initial.{name}", f"not a part of this scene; expected one of {parts}")
            check_value(fraction, f"initial.{name}", minimum=0.0, strict=False)
            require(hi(fraction) <= 1.0, f"initial.{name}",
                    f"expected a fraction of travel in [0, 1] (0 closed, 1 open), got {fraction}")

    def sample_scene(self, seed: int) -> Scene:
        """A deterministic draw: the same seed gives the same scene. The initial state is drawn after the
        objects (and only for ranges), so a domain without ranges there draws exactly the scenes it did."""
        rng = np.random.default_rng(seed)
        objects = tuple(o.sample(rng) for o in self.objects)
        initial = {name: float(rng.uniform(*f)) if isinstance(f, tuple) else float(f)
                   for name, f in self.initial.items()}
        return Scene(self.name, seed, objects, initial)


class DomainFolderError(CipTampError):
    """``--domain PATH`` that is not a domain folder."""


SCENE_FILE = "scene.yaml"


def domains_dir() -> Path:
    return data_dir("domains")


def available_domains() -> list[str]:
    return sorted(p.parent.name for p in domains_dir().glob("*/scene.yaml"))


def domain_dir(name_or_path: str | Path) -> Path:
    """The folder of a domain given by name (``kitchen``) or by path (``./my_kitchen``), which must hold a
    ``scene.yaml``; otherwise one line: the known names, or what the folder lacks."""
    folder = domain_folder(name_or_path)
    if (folder / SCENE_FILE).is_file():
        return folder
    if not is_domain_path(name_or_path):
        raise UnknownNameError("domain", str(name_or_path), available_domains())
    problem = "no such folder" if not folder.exists() else f"not a domain folder: it holds no {SCENE_FILE}"
    raise DomainFolderError(f"domain '{name_or_path}': {problem}; give a shipped domain's name or a folder "
                            f"holding {SCENE_FILE} (docs/your-first-skill.md)")


def _scene_path(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    return path if path.suffix in (".yaml", ".yml") else domain_dir(name_or_path) / SCENE_FILE


def _base_path(path: Path, base: str) -> Path:
    """The scene file an ``extends`` names: a scene file or a domain folder relative to ``path`` (a value
    with a ``/``), or a shipped domain's name -- never a folder of the current directory, so a user's
    domain extends the shipped kitchen wherever the command runs."""
    if base.endswith((".yaml", ".yml")):
        return path.parent / base
    if "/" in base:
        return _scene_path(path.parent / base)
    if base not in available_domains():
        raise UnknownNameError("domain", base, available_domains())
    return domains_dir() / base / SCENE_FILE


def extended_folder(folder: Path) -> Path | None:
    """The folder of the domain that ``folder``'s scene file extends, when that is another folder (its
    planning domain is then the base of this one's, :mod:`cip_tamp.scene.planning_domain`)."""
    data = read_yaml(folder / SCENE_FILE) if (folder / SCENE_FILE).is_file() else None
    base = data.get("extends") if isinstance(data, dict) else None
    if not isinstance(base, str):
        return None
    try:
        base_folder = _base_path(folder / SCENE_FILE, base).parent.resolve()
    except CipTampError as err:
        raise ConfigError(str(folder / SCENE_FILE), "extends", str(err)) from None
    return None if base_folder == folder.resolve() else base_folder


def _scene_data(path: Path, seen: tuple[Path, ...] = ()) -> dict:
    """The file's mapping with its ``extends`` chain merged in (a base is checked on its own first, so an
    error in it names the base's file). ``add_objects`` appends to the base's objects, after them, so every
    base object is drawn per seed exactly as in the base."""
    data = read_yaml(path)
    if not isinstance(data, dict) or "extends" not in data:
        if isinstance(data, dict) and "add_objects" in data:
            raise ConfigError(str(path), "add_objects", "adds to a base scene's objects; give 'extends: "
                                                        "BASE' too, or list them under 'objects'")
        return data
    data = dict(data)
    base = data.pop("extends")
    if not isinstance(base, str):
        raise ConfigError(str(path), "extends", f"expected a domain name or a scene file, got {base!r}")
    try:
        base_path = _base_path(path, base)
    except CipTampError as err:
        raise ConfigError(str(path), "extends", str(err)) from None
    if base_path.resolve() in seen:
        raise ConfigError(str(path), "extends", f"'{base}' extends this file again (a cycle)")
    base_data = _scene_data(base_path, (*seen, base_path.resolve()))
    from_dict(Domain, base_data, str(base_path))
    added = data.pop("add_objects", [])
    if not isinstance(added, list):
        raise ConfigError(str(path), "add_objects", f"expected a list of objects, got {added!r}")
    objects = data.get("objects", base_data.get("objects", []))
    return {**base_data, **data, **({"objects": [*objects, *added]} if added else {})}


def load_domain(name_or_path: str | Path) -> Domain:
    """A domain by name (``kitchen``), by folder (``./my_kitchen``) or by path to a ``scene.yaml``."""
    path = _scene_path(name_or_path)
    return replace(from_dict(Domain, _scene_data(path, (path.resolve(),)), str(path)), source=str(path))
