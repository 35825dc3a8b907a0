"""Domains: ``domains/<name>/scene.yaml`` loaded into typed specs, and scenes sampled from them by seed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from cip_tamp.errors import UnknownNameError
from cip_tamp.paths import data_dir
from cip_tamp.scene.articulation import Articulation, Part, pose
from cip_tamp.scene.cabinet import CabinetSpec, build_cabinet
from cip_tamp.scene.mechanisms import LeverSpec, SlideSpec, build_lever, build_slide
from cip_tamp.scene.params import Value, check_value, resolve, value
from cip_tamp.schema import load_yaml, require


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
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        require(len(self.objects) >= 1, "objects", "expected at least one object")
        names = [o.name for o in self.objects] + [n for o in self.objects for n in getattr(o, o.kind).part_names()]
        dup = sorted({n for n in names if names.count(n) > 1})
        require(not dup, "objects", f"object and part names must be unique; repeated: {dup}")

    def sample_scene(self, seed: int) -> Scene:
        """A deterministic draw: the same seed gives the same scene."""
        rng = np.random.default_rng(seed)
        return Scene(self.name, seed, tuple(o.sample(rng) for o in self.objects))


def domains_dir() -> Path:
    return data_dir("domains")


def available_domains() -> list[str]:
    return sorted(p.parent.name for p in domains_dir().glob("*/scene.yaml"))


def load_domain(name_or_path: str | Path) -> Domain:
    """A domain by name (``kitchen``) or by path to a ``scene.yaml``."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = domains_dir() / str(name_or_path) / "scene.yaml"
        if not path.exists():
            raise UnknownNameError("domain", str(name_or_path), available_domains())
    return replace(load_yaml(Domain, path), source=str(path))
