"""Goals in PDDL: a formula (``"(open drawer1)"``, ``"(and ...)"``) or a problem file's ``(:goal ...)``.

A problem file names its domain and goal only: the objects and the initial state come from the world
(grounded, never typed in), so ``:objects`` and ``:init`` are refused rather than silently ignored.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cip_tamp.errors import CipTampError
from cip_tamp.pddl import Formula, formula_from_sexpr, parse_formula
from cip_tamp.schema import read_text
from cip_tamp.sexpr import PddlSyntaxError, SList, Sym, read_sexpr


class GoalError(CipTampError):
    """A goal that cannot be used (malformed, or a problem file that does not fit)."""


@dataclass(frozen=True)
class Goal:
    """A goal as the user wrote it and as parsed (a run executes several in order)."""

    text: str
    formula: Formula


def parse_goal(text: str) -> Formula:
    """A goal formula; a syntax error names the column."""
    try:
        return parse_formula(text)
    except PddlSyntaxError as err:
        raise GoalError(f"goal: {err}") from None


def read_problem_file(path: Path | str) -> tuple[str, Formula]:
    """``(define (problem P) (:domain D) (:goal G))`` → ``(D, G)``."""
    path = Path(path)
    text = read_text(path, "problem file")
    try:
        root = read_sexpr(text)
        if not (isinstance(root, SList) and root.items and isinstance(root.items[0], Sym)
                and root.items[0].text == "define"):
            raise PddlSyntaxError(text, root.pos, "expected (define (problem NAME) (:domain NAME) (:goal ...))")
        domain = goal = None
        for node in root.items[2:]:
            head = node.items[0].text if isinstance(node, SList) and node.items and isinstance(node.items[0], Sym) else ""
            if head == ":domain" and len(node.items) == 2 and isinstance(node.items[1], Sym):
                domain = node.items[1].text
            elif head == ":goal" and len(node.items) == 2:
                goal = formula_from_sexpr(text, node.items[1])
            elif head in (":objects", ":init"):
                raise PddlSyntaxError(text, node.pos, f"remove {head}: objects and the initial state are "
                                                      "grounded from the world")
            else:
                raise PddlSyntaxError(text, node.pos, "expected (:domain NAME) or (:goal FORMULA)")
        if domain is None or goal is None:
            raise PddlSyntaxError(text, root.pos, f"missing {'(:domain NAME)' if domain is None else '(:goal ...)'}")
    except PddlSyntaxError as err:
        raise GoalError(f"{path}: {err}") from None
    return domain, goal
