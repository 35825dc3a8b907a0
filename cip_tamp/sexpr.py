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
    """Text that is not the PDDL we expected; the message gives the line and column, and quotes that line."""

    def __init__(self, text: str, pos: int, problem: str) -> None:
        self.pos, self.problem = pos, problem
        start = text.rfind("\n", 0, pos) + 1
        end = len(text) if (end := text.find("\n", pos)) < 0 else end
        line, col = text.count("\n", 0, pos) + 1, pos - start + 1
        where = f"line {line}, column {col}" if "\n" in text else f"column {col}"
        # quote the line it goes wrong on (a goal is one line): a file's first line is often a comment
        super().__init__(f"malformed PDDL at {where} of {_excerpt(text[start:end])!r}: {problem}")


def _column(text: str, pos: int) -> int:
    return pos - (text.rfind("\n", 0, pos) + 1)


def _starts_line(text: str, pos: int) -> bool:
    return not text[text.rfind("\n", 0, pos) + 1:pos].strip()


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
    misaligned: int | None = None  # the first form closed by a ')' on its own line left of its '('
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
            if misaligned is None and _starts_line(text, pos) and _column(text, pos) < _column(text, start):
                misaligned = start
            node: SExpr = SList(tuple(items), start)
        else:
            node = Sym(token.lower(), pos)
        if stack:
            stack[-1][1].append(node)
        else:
            result = node
    if stack:
        raise PddlSyntaxError(text, _unclosed(text, stack, misaligned), "this '(' is never closed")
    if result is None:
        raise PddlSyntaxError(text, len(text), "empty; expected an expression like '(open drawer1)'")
    return result


def _unclosed(text: str, stack: list[tuple[int, list[SExpr]]], misaligned: int | None) -> int:
    """Where the missing ')' belongs. The text ended with forms open, but the form left unclosed is
    seldom the outermost one: each later ')' closed the form before it. The indentation says which:
    the first form with a part that starts a line at or left of the form's own '(' (it took in its
    next sibling), else a form a ')' on its own line closed from left of its '(' (that ')' lines up
    with an outer form), else the innermost form still open."""
    forms: list[tuple[int, tuple[SExpr, ...]]] = []
    todo = [(start, tuple(items)) for start, items in stack]
    while todo:
        start, items = todo.pop(0)
        forms.append((start, items))
        todo += [(item.pos, item.items) for item in items if isinstance(item, SList)]
    for start, items in sorted(forms, key=lambda form: form[0]):
        if any(_starts_line(text, item.pos) and _column(text, item.pos) <= _column(text, start) for item in items):
            return start
    return misaligned if misaligned is not None else stack[-1][0]
