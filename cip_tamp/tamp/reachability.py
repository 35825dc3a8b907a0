"""Relaxed reachability: which goal facts no sequence of the registered skills can ever make true.

Why: "no plan" is not an answer a user can act on. Ignoring delete effects (and treating negative
conditions on changeable facts as satisfiable) over-approximates what skills can reach, so a fact this
reports unreachable is truly unreachable -- and if no skill even *adds* that predicate for that type,
the fix is a missing skill, which we say.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import And, Atom, Formula, Imply, Not, Or, Quantified
from cip_tamp.tamp.domain import PlanningDomain
from cip_tamp.tamp.grounding import Fact, GroundedState

Binding = Mapping[str, str]


@dataclass(frozen=True)
class _Relaxed:
    domain: PlanningDomain
    state: GroundedState
    reached: set[Fact]
    deleted: set[Fact]

    def of_type(self, type_name: str) -> list[str]:
        return [o for o, t in self.state.objects.items() if self.domain.is_a(t, type_name)]

    def fact(self, atom: Atom, binding: Binding) -> Fact:
        return (atom.predicate, *(binding[a[1:]] if a.startswith("?") else a for a in atom.args))

    def can_be(self, formula: Formula, value: bool, binding: Binding) -> bool:
        """Can ``formula`` take truth ``value`` in some relaxed-reachable state?"""
        if isinstance(formula, Atom):
            fact = self.fact(formula, binding)
            initially = fact in self.state.facts
            if formula.predicate in self.domain.static_predicates:
                return initially == value
            return fact in self.reached if value else (not initially or fact in self.deleted)
        if isinstance(formula, Not):
            return self.can_be(formula.arg, not value, binding)
        if isinstance(formula, Imply):
            return self.can_be(Or((Not(formula.left), formula.right)), value, binding)
        if isinstance(formula, (And, Or)):
            parts = (self.can_be(f, value, binding) for f in formula.args)
            return all(parts) if isinstance(formula, And) == value else any(parts)
        parts = (self.can_be(formula.body, value, {**binding, **dict(zip(names, objs))})
                 for names, objs in self.bindings(formula.variables))
        return all(parts) if (formula.kind == "forall") == value else any(parts)

    def bindings(self, variables: Iterable[tuple[str, str]]) -> Iterable[tuple[tuple[str, ...], tuple[str, ...]]]:
        variables = tuple(variables)
        names = tuple(v for v, _ in variables)
        for objs in itertools.product(*(self.of_type(t) for _, t in variables)):
            yield names, objs


def _relax(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState) -> _Relaxed:
    relaxed = _Relaxed(domain, state, set(state.facts), set())
    grounded = []
    for skill in skills:
        action = skill.spec.pddl
        for names, objs in relaxed.bindings(action.parameters.items()):
            grounded.append((action, dict(zip(names, objs))))
    changed = True
    while changed:
        changed = False
        for action, binding in grounded:
            if all(relaxed.can_be(f, True, binding) for f in action.preconditions):
                new_add = {relaxed.fact(a, binding) for a in action.add_atoms} - relaxed.reached
                new_del = {relaxed.fact(a, binding) for a in action.delete_atoms} - relaxed.deleted
                if new_add or new_del:
                    relaxed.reached.update(new_add)
                    relaxed.deleted.update(new_del)
                    changed = True
    return relaxed


def _show(formula: Formula, binding: Binding, relaxed: _Relaxed) -> str:
    if isinstance(formula, Atom):
        return f"({' '.join(relaxed.fact(formula, binding))})"
    if isinstance(formula, Not):
        return f"(not {_show(formula.arg, binding, relaxed)})"
    return "a compound goal condition"


@dataclass(frozen=True)
class Unreachable:
    """A goal conjunct no skill sequence reaches: its PDDL text and, for a positive atom, the fact."""

    text: str
    fact: Fact | None


def unreachable_goals(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState,
                      goal: Formula) -> list[Unreachable]:
    """The goal's conjuncts (instantiated for ``forall``) that no skill sequence reaches."""
    relaxed = _relax(domain, list(skills), state)
    out: list[Unreachable] = []

    def visit(formula: Formula, binding: Binding) -> None:
        if isinstance(formula, And):
            for part in formula.args:
                visit(part, binding)
        elif isinstance(formula, Quantified) and formula.kind == "forall":
            for names, objs in relaxed.bindings(formula.variables):
                visit(formula.body, {**binding, **dict(zip(names, objs))})
        elif not relaxed.can_be(formula, True, binding):
            fact = relaxed.fact(formula, binding) if isinstance(formula, Atom) else None
            out.append(Unreachable(_show(formula, binding, relaxed), fact))

    visit(goal, {})
    return out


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
