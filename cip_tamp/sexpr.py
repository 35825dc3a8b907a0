"""S-expressions with positions: the first step of reading PDDL text (goals, problem and domain files).

Why positions: PDDL is user input, and a mistake must be reported as one line that says *where*
("line 7, column 3: this '(' is never closed") so the user can go there.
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
