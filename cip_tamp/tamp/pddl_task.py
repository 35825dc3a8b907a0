"""Skills + domain + grounded state + goal → PDDL domain and problem text, for engines run as programs.

Why our own writer and not unified-planning's ``PDDLWriter``: a UP problem needs a UP environment,
whose construction imports UP's engines (ConfigSpace → scipy.stats, over a second of ``cip-tamp plan``'s
start-up). Names are rewritten as UP's writer does (lower case, only ``[a-z0-9_-]``, starting with a
letter, no PDDL keyword) and kept unique; :attr:`PddlTask.original` maps a plan's names back.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import ROOT_TYPE, Atom, Formula, FormulaFold, Quantified
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.checks import require_declared_type
from cip_tamp.tamp.grounding import GroundedState

_KEYWORDS = frozenset((
    "define", "domain", "requirements", "types", "constants", "predicates", "problem", "either", "number",
    "action", "parameters", "precondition", "effect", "and", "forall", "or", "not", "imply", "exists",
    "derived", "objects", "init", "goal", "when", "metric", "minimize", "maximize", "object", "strips",
    "typing", "adl", "equality"))


@dataclass(frozen=True)
class PddlTask:
    """The two PDDL texts, and each written name (action or object) → the name it was written for."""

    domain: str
    problem: str
    original: Mapping[str, str]
    goal_action: str | None  # the added action that reaches the goal, if asked for (last in a plan)


class _Names:
    """One PDDL name per (kind, name), unique over the whole task."""

    def __init__(self) -> None:
        self.written: dict[tuple[str, str], str] = {}
        self.used: set[str] = set()

    def __call__(self, kind: str, name: str) -> str:
        if (kind, name) not in self.written:
            pddl = re.sub(r"[^0-9a-z_-]", "_", name.lower())
            pddl = pddl if re.match(r"[a-z]", pddl) else f"x_{pddl}"
            while pddl in _KEYWORDS or pddl in self.used:
                pddl += "_"
            self.used.add(pddl)
            self.written[(kind, name)] = pddl
        return self.written[(kind, name)]


class _Render(FormulaFold[str, Mapping[str, str]]):
    """A formula as PDDL text; the environment maps bound variables to their written names."""

    def __init__(self, domain: PlanningDomain, names: _Names) -> None:
        self.domain, self.names = domain, names

    def atom(self, atom: Atom, env: Mapping[str, str]) -> str:
        args = [env[a[1:]] if a.startswith("?") else self.names("object", a) for a in atom.args]
        return f"({' '.join((self.names('predicate', atom.predicate), *args))})"

    def negate(self, value: str) -> str:
        return f"(not {value})"

    def conjoin(self, values: list[str]) -> str:
        return f"(and {' '.join(values)})"

    def disjoin(self, values: list[str]) -> str:
        return f"(or {' '.join(values)})"

    def imply(self, left: str, right: str) -> str:
        return f"(imply {left} {right})"

    def typed(self, variables: Iterable[tuple[str, str]], env: dict[str, str]) -> str:
        """``?x - door ...``, each variable's written name added to ``env``."""
        out = []
        for name, type_name in variables:
            env[name] = "?" + self.names("variable", name)
            out.append(f"{env[name]} - {self.names('type', require_declared_type(self.domain, type_name))}")
        return " ".join(out)

    def quantify(self, formula: Quantified, env: Mapping[str, str], body: Callable[[Mapping[str, str]], str]) -> str:
        inner = dict(env)
        typed = self.typed(formula.variables, inner)
        return f"({formula.kind} ({typed}) {body(inner)})"


def _action(render: _Render, skill: CIP) -> str:
    spec = skill.spec.pddl
    env: dict[str, str] = {}
    params = render.typed(spec.parameters.items(), env)
    pre = render.conjoin([render(f, env) for f in spec.preconditions])
    effects = [render.negate(render(a, env)) for a in spec.delete_atoms] + [render(a, env) for a in spec.add_atoms]
    name = render.names("action", skill.spec.name)
    return f" (:action {name}\n  :parameters ({params})\n  :precondition {pre}\n  :effect {render.conjoin(effects)})"


def write_task(domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState, goal: Formula,
               goal_action: bool = False) -> PddlTask:
    """The task as PDDL. With ``goal_action`` the goal becomes the precondition of one more action that
    sets a fresh goal atom -- what an optimal Fast Downward search needs to avoid axioms for a complex goal."""
    names = _Names()
    render = _Render(domain, names)

    def type_of(name: str) -> str:
        return ROOT_TYPE if name == ROOT_TYPE else names("type", require_declared_type(domain, name))

    types = " ".join(f"{type_of(t)} - {type_of(p)}" for t, p in domain.types.items())
    predicates = [" ".join(filter(None, (f"({names('predicate', p)}", render.typed(params, {})))) + ")"
                  for p, params in domain.predicates.items()]
    actions = [_action(render, s) for s in skills]
    goal_text = render(goal, {})
    reach = None
    if goal_action:
        reached, reach = names("predicate", "goal"), names("action", "reach_goal")
        predicates.append(f"({reached})")
        actions.append(f" (:action {reach}\n  :parameters ()\n  :precondition {goal_text}\n  :effect ({reached}))")
        goal_text = f"({reached})"
    objects = " ".join(f"{names('object', o)} - {type_of(t)}" for o, t in state.objects.items())
    # The goal action names objects in the domain: there they must be constants (as UP's writer does).
    constants, objects = (f"\n (:constants {objects})", "") if goal_action else ("", objects)
    domain_text = (f"(define (domain {names('domain', domain.name)})\n (:requirements :adl)\n (:types {types})"
                   f"{constants}\n (:predicates {' '.join(predicates)})\n" + "\n".join(actions) + ")\n")
    facts = " ".join(f"({' '.join(names(k, n) for k, n in zip(('predicate',) + ('object',) * len(f), f))})"
                     for f in sorted(state.facts))
    problem_text = (f"(define (problem task) (:domain {names('domain', domain.name)})\n (:objects {objects})\n"
                    f" (:init {facts})\n (:goal {goal_text}))\n")
    original = {pddl: name for (kind, name), pddl in names.written.items() if kind in ("action", "object")}
    return PddlTask(domain_text, problem_text, original, reach)
