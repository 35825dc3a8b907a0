"""Skills + domain + grounded state + goal → a unified-planning ``Problem``.

Why build it in code rather than write PDDL text: the actions come from the registered skills'
``skill.yaml`` (parameters, precondition, add/delete atoms), the initial state from the world, and each
name is checked against the domain first, so the user sees "unknown predicate 'opn'; known: ..."
instead of a planner's parse error. :func:`build_problem` is separate from solving so tests can
inspect the problem.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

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
from cip_tamp.errors import UnknownNameError
from cip_tamp.pddl import And as FAnd
from cip_tamp.pddl import Atom, Formula, Imply, Quantified
from cip_tamp.pddl import Not as FNot
from cip_tamp.pddl import Or as FOr
from cip_tamp.tamp.domain import ROOT_TYPE, PlanningDomain, PlanningDomainError
from cip_tamp.tamp.grounding import GroundedState

get_environment().credits_stream = None  # unified-planning would print a banner on stdout


class TypeMismatchError(PlanningDomainError):
    """An object or variable of the wrong type in a predicate."""


def check_formula(formula: Formula, domain: PlanningDomain, objects: Mapping[str, str],
                  variables: Mapping[str, str], where: str) -> None:
    """Every predicate known with its arity, every argument a bound variable or a known object of the
    right type. ``variables`` maps names without ``?`` to types; ``where`` names the source."""
    if isinstance(formula, Atom):
        domain.check_predicate(formula.predicate, len(formula.args))
        for arg, (param, param_type) in zip(formula.args, domain.predicates[formula.predicate]):
            if arg.startswith("?"):
                if arg[1:] not in variables:
                    raise UnknownNameError(f"variable in {where}", arg, [f"?{v}" for v in variables])
                arg_type = variables[arg[1:]]
            elif arg in objects:
                arg_type = objects[arg]
            else:
                raise UnknownNameError(f"object in {where}", arg, list(objects))
            if not domain.is_a(arg_type, param_type):
                raise TypeMismatchError(where, f"in {formula}: '{arg}' is a {arg_type}, but ?{param} of "
                                               f"'{formula.predicate}' must be a {param_type}")
    elif isinstance(formula, FNot):
        check_formula(formula.arg, domain, objects, variables, where)
    elif isinstance(formula, (FAnd, FOr)):
        for part in formula.args:
            check_formula(part, domain, objects, variables, where)
    elif isinstance(formula, Imply):
        check_formula(formula.left, domain, objects, variables, where)
        check_formula(formula.right, domain, objects, variables, where)
    else:
        for _, type_name in formula.variables:
            domain.check_type(type_name)
        check_formula(formula.body, domain, objects, {**variables, **dict(formula.variables)}, where)


def check_skill(skill: CIP, domain: PlanningDomain) -> None:
    """The skill's PDDL action uses only this domain's types and predicates."""
    action = skill.spec.pddl
    for type_name in action.parameters.values():
        domain.check_type(type_name)
    where = f"skill '{skill.spec.name}'"
    for formula in (*action.preconditions, *action.add_atoms, *action.delete_atoms):
        check_formula(formula, domain, {}, action.parameters, where)
    static = domain.static_predicates & {a.predicate for a in (*action.add_atoms, *action.delete_atoms)}
    if static:
        raise PlanningDomainError(where, f"changes static predicate(s) {sorted(static)}, which the world "
                                         "only lists; a skill may change joint predicates only")


class _Compiler:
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
        if name == ROOT_TYPE:
            raise PlanningDomainError(self.domain.source, "declare a type for every parameter instead of "
                                                          "the bare 'object'")
        if name not in self.types:
            parent = self.domain.types[name]
            self.types[name] = UserType(name, None if parent == ROOT_TYPE else self._type(parent))
        return self.types[name]

    def expr(self, formula: Formula, env: Mapping[str, upm.FNode | upm.Parameter | upm.Variable]) -> upm.FNode:
        if isinstance(formula, Atom):
            args = [env[a[1:]] if a.startswith("?") else self.objects[a] for a in formula.args]
            return self.fluents[formula.predicate](*args)
        if isinstance(formula, FNot):
            return Not(self.expr(formula.arg, env))
        if isinstance(formula, (FAnd, FOr)):
            parts = [self.expr(f, env) for f in formula.args]
            if not parts:
                return TRUE() if isinstance(formula, FAnd) else Not(TRUE())
            return And(*parts) if isinstance(formula, FAnd) else Or(*parts)
        if isinstance(formula, Imply):
            return Implies(self.expr(formula.left, env), self.expr(formula.right, env))
        assert isinstance(formula, Quantified)
        variables = [Variable(name, self._type(t)) for name, t in formula.variables]
        body = self.expr(formula.body, {**env, **{v.name: v for v in variables}})
        return (Forall if formula.kind == "forall" else Exists)(body, *variables)

    def action(self, skill: CIP) -> InstantaneousAction:
        spec = skill.spec.pddl
        action = InstantaneousAction(skill.spec.name, **{p: self._type(t) for p, t in spec.parameters.items()})
        env = {p: action.parameter(p) for p in spec.parameters}
        for formula in spec.preconditions:
            action.add_precondition(self.expr(formula, env))
        for atom in spec.delete_atoms:
            action.add_effect(self.expr(atom, env), False)
        for atom in spec.add_atoms:
            action.add_effect(self.expr(atom, env), True)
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
    problem.add_goal(compiler.expr(goal, {}))
    return problem
