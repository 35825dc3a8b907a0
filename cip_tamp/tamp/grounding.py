"""The initial state, computed from the world by each predicate's declared test -- never typed in.

Why a small read-only :class:`WorldView`: grounding needs only object names and types, each object's
joint position and range, the scene's static relations and where one part moving stops against another
(relations that depend on the state, such as an open drawer holding the door open). The PyBullet world,
the planning scene or a plain :class:`WorldSnapshot` (tests, benchmarks, a real robot's state estimate)
can all provide that, and the executor re-grounds after each step with the same code.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from itertools import permutations
from typing import Protocol

from cip_tamp.errors import CipTampError, UnknownNameError
from cip_tamp.pddl import Atom, Binding, Formula, OverObjects, instantiate
from cip_tamp.scene.conditions import travel_fraction
from cip_tamp.scene.planning_domain import PlanningDomain

Fact = tuple[str, ...]  # ("open", "door1"), ("blocks", "door1", "drawer1")


class WorldView(Protocol):
    """What grounding reads from a world; all of it read-only."""

    def object_types(self) -> Mapping[str, str]:
        """PDDL object name → its domain type (``{"door1": "door", "drawer1": "drawer"}``)."""
        ...

    def joint_position(self, obj: str) -> float:
        """The object's joint position now (rad or m)."""
        ...

    def joint_range(self, obj: str) -> tuple[float, float]:
        """The joint positions at the object's ``(closed, open)`` ends (either order)."""
        ...

    def relations(self) -> Iterable[Fact]:
        """Static facts the scene declares, e.g. ``("blocks", "door1", "drawer1")``."""
        ...

    def sweep_stop(self, moving: str, obstacle: str, opening: bool) -> float:
        """The fraction of ``moving``'s travel at which moving it from one end (closed if ``opening``,
        else open) towards the other stops against ``obstacle`` where that is now (the far end: nothing
        stops it)."""
        ...


@dataclass(frozen=True)
class ArticulatedObject:
    """One object of a :class:`WorldSnapshot`: its type, joint position and ``(closed, open)`` ends."""

    type: str
    position: float
    closed: float
    open: float


@dataclass(frozen=True)
class WorldSnapshot:
    """A :class:`WorldView` held in memory: a state estimate, a test fixture, a generated benchmark."""

    objects: dict[str, ArticulatedObject]
    static: tuple[Fact, ...] = field(default=())
    stops: Mapping[tuple[str, str, bool], float] = field(default_factory=dict)  # (moving, obstacle, opening)

    def object_types(self) -> Mapping[str, str]:
        return {name: o.type for name, o in self.objects.items()}

    def _get(self, obj: str) -> ArticulatedObject:
        if obj not in self.objects:
            raise UnknownNameError("object", obj, list(self.objects))
        return self.objects[obj]

    def joint_position(self, obj: str) -> float:
        return self._get(obj).position

    def joint_range(self, obj: str) -> tuple[float, float]:
        o = self._get(obj)
        return o.closed, o.open

    def relations(self) -> Iterable[Fact]:
        return self.static

    def sweep_stop(self, moving: str, obstacle: str, opening: bool) -> float:
        for name in (moving, obstacle):
            self._get(name)
        return self.stops.get((moving, obstacle, opening), 1.0 if opening else 0.0)


class GroundingError(CipTampError):
    """The world does not fit the domain (unknown type, a relation naming an unknown object, ...)."""


@dataclass(frozen=True)
class GroundedState:
    """Objects with their types and the facts true now (everything else is false: closed world), with
    the domain's type hierarchy (type → parent) that quantifiers over the objects range by."""

    objects: dict[str, str]
    facts: frozenset[Fact]
    types: Mapping[str, str]

    def holds(self, *fact: str) -> bool:
        return tuple(fact) in self.facts


def ground(domain: PlanningDomain, world: WorldView) -> GroundedState:
    """Evaluate every predicate's test on ``world``: joint tests per object, sweeps per pair of objects,
    static facts as listed."""
    objects = dict(world.object_types())
    for name, type_name in objects.items():
        if type_name not in domain.types:
            raise GroundingError(f"object '{name}' has type '{type_name}', which domain '{domain.name}' "
                                 f"does not declare (types: {', '.join(sorted(domain.types))})")
    facts: set[Fact] = set()
    for pred, test in domain.tests.items():
        if test.joint is None:
            continue
        ((_, param_type),) = domain.predicates[pred]
        for name, type_name in objects.items():
            if domain.is_a(type_name, param_type):
                closed, open_ = world.joint_range(name)
                if test.joint(travel_fraction(world.joint_position(name), closed, open_)):
                    facts.add((pred, name))
    for fact in world.relations():
        pred, *args = fact
        if pred not in domain.static_predicates:
            raise GroundingError(f"the scene lists {_show(fact)}, but '{pred}' is not a static predicate of "
                                 f"domain '{domain.name}' ({', '.join(sorted(domain.static_predicates)) or 'none'})")
        domain.check_predicate(pred, len(args))
        for arg, (_, param_type) in zip(args, domain.predicates[pred]):
            if arg not in objects:
                raise UnknownNameError("object", f"{arg} (in {_show(fact)})", list(objects))
            if not domain.is_a(objects[arg], param_type):
                raise GroundingError(f"{_show(fact)}: '{arg}' is a {objects[arg]}, not a {param_type}")
        facts.add(tuple(fact))
    facts.update(_sweep_facts(domain, world, objects))
    return GroundedState(objects, frozenset(facts), domain.types)


def _sweep_facts(domain: PlanningDomain, world: WorldView, objects: Mapping[str, str]) -> set[Fact]:
    """``(pred a b)`` for every typed pair whose moving part is stopped before its ``short_of`` band holds."""
    facts: set[Fact] = set()
    for pred, test in domain.tests.items():
        if test.sweep is None:
            continue
        moving_at, band, opening = domain.sweep(pred)
        params = domain.predicates[pred]
        for args in permutations(objects, 2):
            typed = all(domain.is_a(objects[a], t) for a, (_, t) in zip(args, params))
            if typed and not band(world.sweep_stop(args[moving_at], args[1 - moving_at], opening)):
                facts.add((pred, *args))
    return facts


def _show(fact: Fact) -> str:
    return f"({' '.join(fact)})"


class _Holds(OverObjects[bool]):
    def __init__(self, state: GroundedState) -> None:
        super().__init__(state.objects, state.types)
        self.facts = state.facts

    def atom(self, atom: Atom, env: Binding) -> bool:
        return instantiate(atom, env) in self.facts

    def negate(self, value: bool) -> bool:
        return not value

    def conjoin(self, values: list[bool]) -> bool:
        return all(values)

    def disjoin(self, values: list[bool]) -> bool:
        return any(values)


def holds(formula: Formula, state: GroundedState, binding: Binding | None = None) -> bool:
    """Does a (goal or precondition) formula hold in ``state``? Variables are bound by ``binding``
    (names without ``?``) or by a quantifier over the objects of its type and its subtypes (closed world)."""
    return _Holds(state)(formula, dict(binding or {}))
