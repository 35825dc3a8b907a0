"""A small PDDL reader for formulas: s-expressions with positions, then typed formula trees.

Why our own and not only unified-planning's reader: skill files, goals and problem files are user
input, and a mistake must be reported as one line that says *where* ("column 12: expected ')'") and
which names are known. The trees here are engine-neutral; ``cip_tamp.tamp`` turns them into
unified-planning expressions and evaluates them for reachability.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from cip_tamp.errors import CipTampError

_TOKEN = re.compile(r"\s+|;[^\n]*|\(|\)|[^\s();]+")


class PddlSyntaxError(CipTampError):
    """Text that is not the PDDL we expected; the message gives the line and column."""

    def __init__(self, text: str, pos: int, problem: str) -> None:
        line = text.count("\n", 0, pos) + 1
        col = pos - (text.rfind("\n", 0, pos) + 1) + 1
        where = f"line {line}, column {col}" if "\n" in text else f"column {col}"
        self.pos, self.problem = pos, problem
        super().__init__(f"malformed PDDL at {where} of {_excerpt(text)!r}: {problem}")


def _excerpt(text: str, limit: int = 60) -> str:
    flat = " ".join(text.split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


@dataclass(frozen=True)
class Sym:
    text: str
    pos: int


@dataclass(frozen=True)
class SList:
    items: tuple[SExpr, ...]
    pos: int


SExpr = Sym | SList


def read_sexpr(text: str) -> SExpr:
    """Exactly one parenthesised s-expression (symbols lower-cased: PDDL is case-insensitive)."""
    stack: list[tuple[int, list[SExpr]]] = []
    result: SExpr | None = None
    for match in _TOKEN.finditer(text):
        token, pos = match.group(), match.start()
        if token[0].isspace() or token[0] == ";":
            continue
        if result is not None:
            raise PddlSyntaxError(text, pos, f"unexpected {token!r} after the end of the expression")
        if token == "(":
            stack.append((pos, []))
            continue
        if not stack and token != ")":
            raise PddlSyntaxError(text, pos, f"expected '(' before {token!r}")
        if token == ")":
            if not stack:
                raise PddlSyntaxError(text, pos, "unbalanced ')'")
            start, items = stack.pop()
            node: SExpr = SList(tuple(items), start)
        else:
            node = Sym(token.lower(), pos)
        if stack:
            stack[-1][1].append(node)
        else:
            result = node
    if stack:
        raise PddlSyntaxError(text, stack[-1][0], "this '(' is never closed")
    if result is None:
        raise PddlSyntaxError(text, len(text), "empty; expected an expression like '(open drawer1)'")
    return result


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


def atoms(formula: Formula) -> list[Atom]:
    """Every atom in ``formula``, in order (for name checks)."""
    if isinstance(formula, Atom):
        return [formula]
    if isinstance(formula, Not):
        return atoms(formula.arg)
    if isinstance(formula, (And, Or)):
        return [a for f in formula.args for a in atoms(f)]
    if isinstance(formula, Imply):
        return atoms(formula.left) + atoms(formula.right)
    return atoms(formula.body)


def free_variables(formula: Formula) -> set[str]:
    """Variables (without ``?``) not bound by a quantifier inside ``formula``."""
    if isinstance(formula, Atom):
        return {a[1:] for a in formula.args if a.startswith("?")}
    if isinstance(formula, Not):
        return free_variables(formula.arg)
    if isinstance(formula, (And, Or)):
        return set().union(*(free_variables(f) for f in formula.args))
    if isinstance(formula, Imply):
        return free_variables(formula.left) | free_variables(formula.right)
    return free_variables(formula.body) - {v for v, _ in formula.variables}


__all__ = [
    "And", "Atom", "Formula", "Imply", "Not", "Or", "PddlSyntaxError", "Quantified", "SExpr", "SList", "Sym",
    "atoms", "formula_from_sexpr", "free_variables", "parse_atom", "parse_formula", "read_sexpr", "typed_list",
]
