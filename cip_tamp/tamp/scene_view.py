"""A :class:`~cip_tamp.tamp.grounding.WorldView` over a scene: the PDDL objects are the scene's parts.

Why here: the scene (``cip_tamp.scene``) describes cabinets, slides and levers; the planner speaks of
typed objects and static relations. This adapter is the one place that maps the two -- a cabinet's door
part is a ``door``, its drawer a ``drawer``, and a cabinet with both declares ``(blocks door drawer)``
(its closed door physically stops the drawer). Joint positions come from ``positions`` (what a world
measures) or default to the scene's initial state (what a freshly reset world starts in: each part
closed unless the scene file's ``initial`` sets it); where one part's motion stops against another is
computed from the scene's geometry (:mod:`cip_tamp.scene.sweep`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

from cip_tamp.errors import UnknownNameError
from cip_tamp.scene.articulation import Part
from cip_tamp.scene.domain import Domain, Scene, SceneObject
from cip_tamp.scene.sweep import sweep_stop
from cip_tamp.tamp.grounding import Fact

if TYPE_CHECKING:
    from cip_tamp.world.world import World


def _kinds(domain: Domain) -> tuple[dict[str, str], list[Fact]]:
    types: dict[str, str] = {}
    relations: list[Fact] = []
    for spec in domain.objects:
        if spec.cabinet is not None:
            door, drawer = spec.cabinet.door, spec.cabinet.drawer
            types.update({door.name: "door"} if door else {})
            types.update({drawer.name: "drawer"} if drawer else {})
            if door and drawer:
                relations.append(("blocks", door.name, drawer.name))
        else:
            types[getattr(spec, spec.kind).name] = spec.kind  # slide, lever
    return types, relations


class SceneView:
    """The scene's parts as typed PDDL objects with joint positions and static relations."""

    def __init__(self, domain: Domain, scene: Scene, positions: Mapping[str, float] | None = None) -> None:
        self._types, self._relations = _kinds(domain)
        self._parts: dict[str, tuple[SceneObject, Part]] = scene.parts
        self._positions = {**scene.initial_positions(), **(positions or {})}
        unknown = sorted(set(self._positions) - set(self._parts))
        if unknown:
            raise UnknownNameError("object", unknown[0], list(self._parts))

    @classmethod
    def from_world(cls, world: World) -> SceneView:
        """The live state of a PyBullet :class:`~cip_tamp.world.world.World` (built from a domain)."""
        positions = {name: world.object(obj.name).joint_state(part.joint)[0]
                     for name, (obj, part) in world.scene.parts.items()}
        return cls(world.domain, world.scene, positions)

    def object_types(self) -> Mapping[str, str]:
        return {name: self._types[name] for name in self._parts}

    def _placed(self, obj: str) -> tuple[SceneObject, Part]:
        if obj not in self._parts:
            raise UnknownNameError("object", obj, list(self._parts))
        return self._parts[obj]

    def _part(self, obj: str) -> Part:
        return self._placed(obj)[1]

    def joint_position(self, obj: str) -> float:
        return self._positions.get(obj, self._part(obj).closed)

    def joint_range(self, obj: str) -> tuple[float, float]:
        part = self._part(obj)
        return part.closed, part.open

    def relations(self) -> Iterable[Fact]:
        return tuple(self._relations)

    def sweep_stop(self, moving: str, obstacle: str, opening: bool) -> float:
        positions = {self._part(name).joint: self.joint_position(name) for name in self._parts}
        return sweep_stop(self._placed(moving), self._placed(obstacle), positions, opening)
