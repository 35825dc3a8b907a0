"""Skills + domain + grounded state + goal → a unified-planning ``Problem``.

Why build it in code rather than write PDDL text: the actions come from the registered skills'
``skill.yaml`` (parameters, precondition, add/delete atoms), the initial state from the world, and each
name is checked against the domain first, so the user sees "unknown predicate 'opn'; known: ..."
instead of a planner's parse error. :func:`build_problem` is separate from solving so tests can
inspect the problem.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

import unified_planning.model as upm
from unified_planning.shortcuts import (
    TRUE,
    And,
    BoolType,
    Exists,
    Fluent,
    Forall,
    Implies,
    InstantaneousAction,
    Not,
    Object,
    Or,
    Problem,
    UserType,
    Variable,
    get_environment,
)

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import ROOT_TYPE, Atom, Formula, FormulaFold, Quantified
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.checks import TypeMismatchError, require_declared_type
from cip_tamp.tamp.grounding import GroundedState

get_environment().credits_stream = None  # unified-planning would print a banner on stdout
__all__ = ["TypeMismatchError", "build_problem"]  # the checks moved to cip_tamp.tamp.checks; the error stays here too


UpEnv = Mapping[str, upm.FNode | upm.Parameter | upm.Variable]


class _Compiler(FormulaFold[upm.FNode, UpEnv]):
    """Holds the UP types, fluents and objects of one problem while formulas are translated."""

    def __init__(self, domain: PlanningDomain, objects: Mapping[str, str]) -> None:
        self.domain = domain
        self.types: dict[str, upm.Type] = {}
        for type_name in domain.types:
            self._type(type_name)
        self.fluents = {name: Fluent(name, BoolType(), **{p: self._type(t) for p, t in params})
                        for name, params in domain.predicates.items()}
        self.objects = {name: Object(name, self._type(t)) for name, t in objects.items()}

    def _type(self, name: str) -> upm.Type:
        if require_declared_type(self.domain, name) not in self.types:
            parent = self.domain.types[name]
            self.types[name] = UserType(name, None if parent == ROOT_TYPE else self._type(parent))
        return self.types[name]

    def atom(self, atom: Atom, env: UpEnv) -> upm.FNode:
        args = [env[a[1:]] if a.startswith("?") else self.objects[a] for a in atom.args]
        return self.fluents[atom.predicate](*args)

    def negate(self, value: upm.FNode) -> upm.FNode:
        return Not(value)

    def conjoin(self, values: list[upm.FNode]) -> upm.FNode:
        return And(*values) if values else TRUE()

    def disjoin(self, values: list[upm.FNode]) -> upm.FNode:
        return Or(*values) if values else Not(TRUE())

    def imply(self, left: upm.FNode, right: upm.FNode) -> upm.FNode:
        return Implies(left, right)

    def quantify(self, formula: Quantified, env: UpEnv, body: Callable[[UpEnv], upm.FNode]) -> upm.FNode:
        variables = [Variable(name, self._type(t)) for name, t in formula.variables]
        inner = body({**env, **{v.name: v for v in variables}})
        return (Forall if formula.kind == "forall" else Exists)(inner, *variables)

    def action(self, skill: CIP) -> InstantaneousAction:
        spec = skill.spec.pddl
        action = InstantaneousAction(skill.spec.name, **{p: self._type(t) for p, t in spec.parameters.items()})
        env = {p: action.parameter(p) for p in spec.parameters}
        for formula in spec.preconditions:
            action.add_precondition(self(formula, env))
        for atom in spec.delete_atoms:
            action.add_effect(self(atom, env), False)
        for atom in spec.add_atoms:
            action.add_effect(self(atom, env), True)
        return action


def build_problem(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState, goal: Formula,
                  name: str = "task") -> Problem:
    """The planning problem; ``goal`` must already be checked (:func:`check_formula`)."""
    compiler = _Compiler(domain, state.objects)
    problem = Problem(name)
    for fluent in compiler.fluents.values():
        problem.add_fluent(fluent, default_initial_value=False)
    problem.add_objects(list(compiler.objects.values()))
    problem.add_actions([compiler.action(s) for s in skills])
    for pred, *args in state.facts:
        problem.set_initial_value(compiler.fluents[pred](*(compiler.objects[a] for a in args)), True)
    problem.add_goal(compiler(goal, {}))
    return problem
