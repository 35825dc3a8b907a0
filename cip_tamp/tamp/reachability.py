"""Relaxed reachability: which goal facts no sequence of the registered skills can ever make true.

Why: "no plan" is not an answer a user can act on. Ignoring delete effects (and treating negative
conditions on changeable facts as satisfiable) over-approximates what skills can reach, so a fact this
reports unreachable is truly unreachable -- and if no skill even *adds* that predicate for that type,
the fix is a missing skill, which we say.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import (
    And,
    Atom,
    Binding,
    Formula,
    Not,
    OverObjects,
    assignments,
    ground_formula,
    instantiate,
)
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.grounding import Fact, GroundedState

Possible = tuple[bool, bool]  # (can be true, can be false) in some relaxed-reachable state


class _Relaxed(OverObjects[Possible]):
    """Which truth values each formula can take once the skills have added what they can (deletes aside)."""

    def __init__(self, domain: PlanningDomain, state: GroundedState) -> None:
        super().__init__(state.objects, state.types)
        self.domain, self.state = domain, state
        self.reached: set[Fact] = set(state.facts)
        self.deleted: set[Fact] = set()

    def atom(self, atom: Atom, env: Binding) -> Possible:
        fact = instantiate(atom, env)
        initially = fact in self.state.facts
        if atom.predicate in self.domain.static_predicates:
            return initially, not initially
        return fact in self.reached, not initially or fact in self.deleted

    def negate(self, value: Possible) -> Possible:
        return value[1], value[0]

    def conjoin(self, values: list[Possible]) -> Possible:
        return all(t for t, _ in values), any(f for _, f in values)

    def disjoin(self, values: list[Possible]) -> Possible:
        return any(t for t, _ in values), all(f for _, f in values)

    def can_hold(self, formula: Formula, binding: Binding) -> bool:
        return self(formula, binding)[0]


def _relax(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState) -> _Relaxed:
    relaxed = _Relaxed(domain, state)
    grounded = [(skill.spec.pddl, binding) for skill in skills
                for binding in assignments(skill.spec.pddl.parameters.items(), state.objects, state.types)]
    changed = True
    while changed:
        changed = False
        for action, binding in grounded:
            if all(relaxed.can_hold(f, binding) for f in action.preconditions):
                new_add = {instantiate(a, binding) for a in action.add_atoms} - relaxed.reached
                new_del = {instantiate(a, binding) for a in action.delete_atoms} - relaxed.deleted
                if new_add or new_del:
                    relaxed.reached.update(new_add)
                    relaxed.deleted.update(new_del)
                    changed = True
    return relaxed


@dataclass(frozen=True)
class Unreachable:
    """A goal conjunct no skill sequence reaches: its PDDL text and, for a positive atom, the fact."""

    text: str
    fact: Fact | None


def _unreachable(conjunct: Formula) -> Unreachable:
    if isinstance(conjunct, Atom):
        return Unreachable(str(conjunct), instantiate(conjunct, {}))
    shown = isinstance(conjunct, Not) and isinstance(conjunct.arg, Atom)
    return Unreachable(str(conjunct) if shown else "a compound goal condition", None)


def unreachable_goals(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState,
                      goal: Formula) -> list[Unreachable]:
    """The goal's conjuncts (instantiated for ``forall``) that no skill sequence reaches."""
    relaxed = _relax(domain, list(skills), state)
    grounded = ground_formula(goal, state.objects, state.types)
    conjuncts = grounded.args if isinstance(grounded, And) else (grounded,)
    return [_unreachable(c) for c in conjuncts if not relaxed.can_hold(c, {})]


def skills_adding(skills: Iterable[CIP], domain: PlanningDomain, fact: Fact, types: Mapping[str, str]) -> list[str]:
    """Names of skills with an add effect that could produce ``fact`` (same predicate, fitting types)."""
    pred, *args = fact
    names = []
    for skill in skills:
        action = skill.spec.pddl
        for atom in action.add_atoms:
            if atom.predicate == pred and all(
                not a.startswith("?") and a == obj or a.startswith("?") and domain.is_a(types[obj], action.parameters[a[1:]])
                for a, obj in zip(atom.args, args)
            ):
                names.append(skill.spec.name)
                break
    return names
