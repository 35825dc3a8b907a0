"""PDDL formulas: typed formula trees read from s-expressions (:mod:`cip_tamp.sexpr`), and the one fold
over them that name checks, the planner's translation, evaluation and reachability parameterise.

Why our own and not only unified-planning's reader: skill files, goals and problem files are user
input, and a mistake must be reported as one line that says *where* ("column 12: expected ')'") and
which names are known. The trees here are engine-neutral; ``cip_tamp.tamp`` turns them into
unified-planning expressions and evaluates them for reachability.
"""

from __future__ import annotations

import itertools
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Generic, TypeVar

from cip_tamp.sexpr import PddlSyntaxError, SExpr, SList, Sym, read_sexpr

# --- formulas --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Atom:
    """``(pred a b)``: arguments are variables (``?x``) or object names."""

    predicate: str
    args: tuple[str, ...]
    pos: int = 0

    def __str__(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})"


@dataclass(frozen=True)
class Not:
    arg: Formula

    def __str__(self) -> str:
        return f"(not {self.arg})"


@dataclass(frozen=True)
class And:
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return f"(and {' '.join(map(str, self.args))})"


@dataclass(frozen=True)
class Or:
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return f"(or {' '.join(map(str, self.args))})"


@dataclass(frozen=True)
class Imply:
    left: Formula
    right: Formula

    def __str__(self) -> str:
        return f"(imply {self.left} {self.right})"


@dataclass(frozen=True)
class Quantified:
    """``forall`` or ``exists`` over typed variables ``((name, type), ...)`` (names without ``?``)."""

    kind: str
    variables: tuple[tuple[str, str], ...]
    body: Formula

    def __str__(self) -> str:
        typed = " ".join(f"?{name} - {type_}" for name, type_ in self.variables)
        return f"({self.kind} ({typed}) {self.body})"


Formula = Atom | Not | And | Or | Imply | Quantified

def typed_list(text: str, items: tuple[SExpr, ...], variables: bool = True) -> tuple[tuple[str, str], ...]:
    """A PDDL typed list: ``?x ?y - door ?z`` → ``(("x", "door"), ("y", "door"), ("z", "object"))``.

    With ``variables=False`` the names are plain (``door drawer - articulated`` in ``:types``).
    """
    out: list[tuple[str, str]] = []
    pending: list[str] = []
    rest = list(items)
    while rest:
        item = rest.pop(0)
        if not isinstance(item, Sym):
            raise PddlSyntaxError(text, item.pos, "expected a name in a typed list")
        if item.text == "-":
            if not pending or not rest or not isinstance(rest[0], Sym):
                raise PddlSyntaxError(text, item.pos, "'-' must sit between names and a type name")
            type_name = rest.pop(0).text
            out += [(n, type_name) for n in pending]
            pending = []
        elif variables and not (item.text.startswith("?") and len(item.text) > 1):
            raise PddlSyntaxError(text, item.pos, f"expected a variable like '?x', got {item.text!r}")
        elif not variables and item.text.startswith("?"):
            raise PddlSyntaxError(text, item.pos, f"expected a name, got the variable {item.text!r}")
        else:
            pending.append(item.text.removeprefix("?"))
    return tuple(out + [(n, "object") for n in pending])


def _formula(text: str, node: SExpr) -> Formula:
    if isinstance(node, Sym):
        raise PddlSyntaxError(text, node.pos, f"expected '(' before {node.text!r}")
    if not node.items:
        raise PddlSyntaxError(text, node.pos, "empty '()'; expected a predicate or a connective")
    head, *rest = node.items
    if not isinstance(head, Sym):
        raise PddlSyntaxError(text, head.pos, "expected a predicate or a connective name after '('")
    word = head.text
    if word in ("and", "or"):
        args = tuple(_formula(text, r) for r in rest)
        return And(args) if word == "and" else Or(args)
    if word == "not":
        if len(rest) != 1:
            raise PddlSyntaxError(text, node.pos, f"'not' takes one argument, got {len(rest)}")
        return Not(_formula(text, rest[0]))
    if word == "imply":
        if len(rest) != 2:
            raise PddlSyntaxError(text, node.pos, f"'imply' takes two arguments, got {len(rest)}")
        return Imply(_formula(text, rest[0]), _formula(text, rest[1]))
    if word in ("forall", "exists"):
        if len(rest) != 2 or not isinstance(rest[0], SList):
            raise PddlSyntaxError(text, node.pos, f"expected ({word} (?x - type) <formula>)")
        return Quantified(word, typed_list(text, rest[0].items), _formula(text, rest[1]))
    if word.startswith(("?", ":")) or word == "-":
        raise PddlSyntaxError(text, head.pos, f"expected a predicate name, got {word!r}")
    for arg in rest:
        if not isinstance(arg, Sym):
            raise PddlSyntaxError(text, arg.pos, f"arguments of '{word}' must be object names or variables")
    return Atom(word, tuple(a.text for a in rest), node.pos)


def parse_formula(text: str) -> Formula:
    """A goal or precondition such as ``(and (open drawer1) (not (open door1)))``."""
    return _formula(text, read_sexpr(text))


def parse_atom(text: str) -> Atom:
    """An effect: one positive atom like ``(open ?d)``."""
    formula = parse_formula(text)
    if not isinstance(formula, Atom):
        raise PddlSyntaxError(text, 0, "an effect must be one atom like '(open ?d)'")
    return formula


def formula_from_sexpr(text: str, node: SExpr) -> Formula:
    """For readers of larger PDDL texts (problem files) that already hold the s-expression."""
    return _formula(text, node)


# --- one walk over formulas ------------------------------------------------------------------------

T = TypeVar("T")
Env = TypeVar("Env")
Binding = Mapping[str, str]  # variable name (without ``?``) → object name
ROOT_TYPE = "object"


class FormulaFold(ABC, Generic[T, Env]):
    """The one walk over a formula tree, bottom-up: a subclass says what an atom is worth in ``env`` and
    how connectives and quantifiers combine the values of the parts.

    Why one: checking names, translating for the planner, evaluating in a state and relaxed reachability
    each walked the tree by hand, and the copies drifted (one quantified over a type's own objects only).
    """

    def __call__(self, formula: Formula, env: Env) -> T:
        if isinstance(formula, Atom):
            return self.atom(formula, env)
        if isinstance(formula, Not):
            return self.negate(self(formula.arg, env))
        if isinstance(formula, (And, Or)):
            parts = [self(f, env) for f in formula.args]
            return self.conjoin(parts) if isinstance(formula, And) else self.disjoin(parts)
        if isinstance(formula, Imply):
            return self.imply(self(formula.left, env), self(formula.right, env))
        return self.quantify(formula, env, lambda inner: self(formula.body, inner))

    @abstractmethod
    def atom(self, atom: Atom, env: Env) -> T: ...

    @abstractmethod
    def negate(self, value: T) -> T: ...

    @abstractmethod
    def conjoin(self, values: list[T]) -> T: ...

    @abstractmethod
    def disjoin(self, values: list[T]) -> T: ...

    def imply(self, left: T, right: T) -> T:
        return self.disjoin([self.negate(left), right])

    @abstractmethod
    def quantify(self, formula: Quantified, env: Env, body: Callable[[Env], T]) -> T:
        """``body(inner_env)`` folds the quantifier's body in an environment the subclass extends."""


def supertypes(types: Mapping[str, str], type_name: str) -> list[str]:
    """``type_name`` and its parents up to ``object``; ``types`` maps each type to its parent."""
    chain = [type_name]
    while chain[-1] != ROOT_TYPE:
        chain.append(types[chain[-1]])
    return chain


def assignments(variables: Iterable[tuple[str, str]], objects: Mapping[str, str],
                types: Mapping[str, str]) -> Iterator[dict[str, str]]:
    """Every binding of the typed ``variables`` to ``objects`` (name → type): as in PDDL, a variable of
    type T ranges over the objects of T and of every subtype of T."""
    variables = tuple(variables)
    ranges = [[o for o, t in objects.items() if type_name in supertypes(types, t)] for _, type_name in variables]
    for values in itertools.product(*ranges):
        yield dict(zip((name for name, _ in variables), values))


def instantiate(atom: Atom, binding: Binding) -> tuple[str, ...]:
    """The fact ``atom`` names under ``binding``: ``(open ?o)`` with ``o=door1`` → ``("open", "door1")``."""
    return (atom.predicate, *(binding[a[1:]] if a.startswith("?") else a for a in atom.args))


class OverObjects(FormulaFold[T, Binding]):
    """A fold in a closed world of typed objects: ``forall`` and ``exists`` are the conjunction and the
    disjunction of the body over every :func:`assignments` of their variables."""

    def __init__(self, objects: Mapping[str, str], types: Mapping[str, str]) -> None:
        self.objects, self.types = objects, types

    def quantify(self, formula: Quantified, env: Binding, body: Callable[[Binding], T]) -> T:
        values = [body({**env, **b}) for b in assignments(formula.variables, self.objects, self.types)]
        return self.conjoin(values) if formula.kind == "forall" else self.disjoin(values)


class _Ground(OverObjects[Formula]):
    def atom(self, atom: Atom, env: Binding) -> Formula:
        predicate, *args = instantiate(atom, env)
        return Atom(predicate, tuple(args), atom.pos)

    def negate(self, value: Formula) -> Formula:
        return Not(value)

    def conjoin(self, values: list[Formula]) -> Formula:
        return And(tuple(part for v in values for part in (v.args if isinstance(v, And) else (v,))))

    def disjoin(self, values: list[Formula]) -> Formula:
        return Or(tuple(values))

    def imply(self, left: Formula, right: Formula) -> Formula:
        return Imply(left, right)


def ground_formula(formula: Formula, objects: Mapping[str, str], types: Mapping[str, str],
                   binding: Binding | None = None) -> Formula:
    """``formula`` without variables or quantifiers (each expanded over the objects), nested ``and``s
    flattened: a top-level ``And``'s arguments are the formula's conjuncts."""
    return _Ground(objects, types)(formula, dict(binding or {}))


class _FreeVariables(FormulaFold[frozenset[str], None]):
    def atom(self, atom: Atom, env: None) -> frozenset[str]:
        return frozenset(a[1:] for a in atom.args if a.startswith("?"))

    def negate(self, value: frozenset[str]) -> frozenset[str]:
        return value

    def conjoin(self, values: list[frozenset[str]]) -> frozenset[str]:
        return frozenset().union(*values)

    disjoin = conjoin

    def quantify(self, formula: Quantified, env: None, body: Callable[[None], frozenset[str]]) -> frozenset[str]:
        return body(None) - {v for v, _ in formula.variables}


def free_variables(formula: Formula) -> set[str]:
    """Variables (without ``?``) not bound by a quantifier inside ``formula``."""
    return set(_FreeVariables()(formula, None))


__all__ = [
    "ROOT_TYPE", "And", "Atom", "Binding", "Formula", "FormulaFold", "Imply", "Not", "Or", "OverObjects",
    "PddlSyntaxError", "Quantified", "SExpr", "SList", "Sym", "assignments", "formula_from_sexpr",
    "free_variables", "ground_formula", "instantiate", "parse_atom", "parse_formula", "read_sexpr",
    "supertypes", "typed_list",
]
