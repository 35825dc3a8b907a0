"""Checks of skills and goals against the domain, before any engine sees them.

Why apart from the translation (:mod:`cip_tamp.tamp.pddl_task`) and the engines: they need no
unified-planning, so ``cip-tamp plan`` checks its input without importing an engine stack, and every
engine gets the same one-line errors ("unknown predicate 'opn'; known: ...", "'drawer1' is a drawer,
but ?d of 'blocks' must be a door", "the goal contradicts itself").
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from cip_tamp.cip.interface import CIP
from cip_tamp.errors import UnknownNameError
from cip_tamp.pddl import ROOT_TYPE, And, Atom, Formula, FormulaFold, Imply, Not, Or, Quantified
from cip_tamp.scene.planning_domain import PlanningDomain, PlanningDomainError


class TypeMismatchError(PlanningDomainError):
    """An object or variable of the wrong type in a predicate."""


class _Check(FormulaFold[None, Mapping[str, str]]):
    """Names and types of one formula; the environment maps bound variables (without ``?``) to types."""

    def __init__(self, domain: PlanningDomain, objects: Mapping[str, str], where: str) -> None:
        self.domain, self.objects, self.where = domain, objects, where

    def atom(self, atom: Atom, env: Mapping[str, str]) -> None:
        self.domain.check_predicate(atom.predicate, len(atom.args))
        for arg, (param, param_type) in zip(atom.args, self.domain.predicates[atom.predicate]):
            if arg.startswith("?"):
                if arg[1:] not in env:
                    raise UnknownNameError(f"variable in {self.where}", arg, [f"?{v}" for v in env])
                arg_type = env[arg[1:]]
            elif arg in self.objects:
                arg_type = self.objects[arg]
            else:
                raise UnknownNameError(f"object in {self.where}", arg, list(self.objects))
            if not self.domain.is_a(arg_type, param_type):
                raise TypeMismatchError(self.where, f"in {atom}: '{arg}' is a {arg_type}, but ?{param} of "
                                                    f"'{atom.predicate}' must be a {param_type}")

    def negate(self, value: None) -> None:
        return None

    def conjoin(self, values: list[None]) -> None:
        return None

    disjoin = conjoin

    def quantify(self, formula: Quantified, env: Mapping[str, str], body: Callable[[Mapping[str, str]], None]) -> None:
        for _, type_name in formula.variables:
            self.domain.check_type(type_name)
        body({**env, **dict(formula.variables)})


def check_formula(formula: Formula, domain: PlanningDomain, objects: Mapping[str, str],
                  variables: Mapping[str, str], where: str) -> None:
    """Every predicate known with its arity, every argument a bound variable or a known object of the
    right type. ``variables`` maps names without ``?`` to types; ``where`` names the source."""
    _Check(domain, objects, where)(formula, variables)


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


def require_declared_type(domain: PlanningDomain, name: str) -> str:
    """``name``, unless it is the bare root type, which engines handle unevenly (a declared type is
    always what was meant)."""
    if name == ROOT_TYPE:
        raise PlanningDomainError(domain.source, "declare a type for every parameter instead of the bare 'object'")
    return name


Simple = bool | Formula


class _Simplify(FormulaFold[Simple, None]):
    """The syntactic simplification unified-planning's simplifier applies to a goal: constants folded,
    double negations dropped, a conjunction holding a formula and its negation is false (and dually)."""

    def atom(self, atom: Atom, env: None) -> Simple:
        return Atom(atom.predicate, atom.args)  # without its text position: equal atoms compare equal

    def negate(self, value: Simple) -> Simple:
        if isinstance(value, bool):
            return not value
        return value.arg if isinstance(value, Not) else Not(value)

    def _join(self, values: list[Simple], absorbing: bool) -> Simple:
        kind = And if not absorbing else Or
        if len(values) == 2 and values[0] == values[1]:
            return values[0]
        kept: dict[Formula, None] = {}
        for value in values:
            if value is absorbing:
                return absorbing
            if isinstance(value, bool):
                continue
            for part in value.args if isinstance(value, kind) else (value,):
                if self.negate(part) in kept:
                    return absorbing
                kept[part] = None
        if not kept:
            return not absorbing
        return next(iter(kept)) if len(kept) == 1 else kind(tuple(kept))

    def conjoin(self, values: list[Simple]) -> Simple:
        return self._join(values, absorbing=False)

    def disjoin(self, values: list[Simple]) -> Simple:
        return self._join(values, absorbing=True)

    def imply(self, left: Simple, right: Simple) -> Simple:
        if isinstance(left, bool):
            return right if left else True
        if isinstance(right, bool):
            return True if right else self.negate(left)
        return True if left == right else Imply(left, right)

    def quantify(self, formula: Quantified, env: None, body: Callable[[None], Simple]) -> Simple:
        inner = body(None)
        return inner if isinstance(inner, bool) else Quantified(formula.kind, formula.variables, inner)


def contradicts_itself(goal: Formula) -> bool:
    """Whether ``goal`` simplifies to false whatever the state, e.g. ``(and (open d) (not (open d)))``."""
    return _Simplify()(goal, None) is False
