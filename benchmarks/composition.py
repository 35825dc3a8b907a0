"""Composition figures: the shipped skills, zero-shot, over the scene families (issue #28).

Each family is a domain in ``domains/`` (the kitchen, and kitchens varied one way each: a mirrored hinge,
wide placement, resized parts, two or three cabinets; docs/scenes.md) with one goal of 2 to 6 plan steps
(every drawer open: 2 steps a cabinet). Each is run like ``cip-tamp evaluate`` on scene seeds 0, 1, ...
(:func:`~cip_tamp.tamp.evaluation.run_scene`: the same failure reasons and contact count), so a family's
figures are reproducible and any scene can be rerun with ``cip-tamp run --domain F --goal G --seed S``.
Every family's goal is planned in its scene 0 before the first scene runs, so bad input costs nothing.
Ctrl-C stops after the scene being run and returns what was measured so far (``"interrupted": true``).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

from cip_tamp.cli.goal_args import check_goals
from cip_tamp.errors import CipTampError
from cip_tamp.paths import data_dir
from cip_tamp.tamp.evaluation import run_scene, summary
from cip_tamp.tamp.goals import Goal, parse_goal
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.session import RunRequest

SHIPPED = (data_dir("skills"),)  # the shipped skills alone: a user's library never moves the figures
DEFAULT_SCENES = 10  # per family: the minimum
QUICK_SCENES = 2

_TWO = "(and (open drawer1) (open drawer2))"
# family (a domain) -> its goal; the number of plan steps is tests/test_families.py's to check
FAMILIES: dict[str, str] = {
    "kitchen": "(open drawer1)",
    "kitchen_mirrored": "(open drawer1)",
    "kitchen_wide": "(open drawer1)",
    "kitchen_resized": "(open drawer1)",
    "kitchen_side_by_side": _TWO,
    "kitchen_two_right": _TWO,
    "kitchen_stacked": _TWO,
    "kitchen_three": "(and (open drawer1) (open drawer2) (open drawer3))",
}


class UnknownFamilyError(CipTampError):
    def __init__(self, name: str) -> None:
        super().__init__(f"--families: unknown family '{name}'; known: {', '.join(FAMILIES)}")


def _chosen(families: str | None) -> list[str]:
    names = list(FAMILIES) if families is None else [n.strip() for n in families.split(",") if n.strip()]
    for name in names:
        if name not in FAMILIES:
            raise UnknownFamilyError(name)
    return names


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _family(name: str, scenes: int, rows: list[dict[str, Any]], say: Callable[[str], None]) -> None:
    """Run the family's scenes, appending each one's row to ``rows`` as it ends (so an interrupt keeps
    the scenes already measured)."""
    goal = FAMILIES[name]
    formula = parse_goal(goal)
    for seed in range(scenes):
        t0 = time.perf_counter()
        row = run_scene(RunRequest(name, goal, formula, seed, skills=SHIPPED))
        rows.append(row)
        outcome = "ok" if row["success"] else row["reason"]
        say(f"composition: {name} scene {seed + 1}/{scenes} (seed {seed}): {outcome} "
            f"({time.perf_counter() - t0:.1f} s)")


def run(quick: bool = False, scenes: int | None = None, families: str | None = None,
        say: Callable[[str], None] = _say) -> dict[str, Any]:
    """Per family (comma-separated names, default all) ``scenes`` scenes (default 10, ``quick`` 2); the
    overall success rate is over all scenes run."""
    names = _chosen(families)
    count = scenes if scenes is not None else QUICK_SCENES if quick else DEFAULT_SCENES
    for name in names:  # bad input (a family's goal no skill reaches, a missing skill) before any scene
        check_goals(name, [Goal(FAMILIES[name], parse_goal(FAMILIES[name]))], SkillLibrary.layered(SHIPPED), 0)
    measured: dict[str, list[dict[str, Any]]] = {}
    interrupted = False
    try:
        for name in names:
            measured[name] = []
            _family(name, count, measured[name], say)
    except KeyboardInterrupt:
        interrupted = True
        say("composition: interrupted; the figures are of the scenes measured so far")
    done = {name: rows for name, rows in measured.items() if rows}
    every = [r for rows in done.values() for r in rows]
    out: dict[str, Any] = {
        "success_rate": sum(r["success"] for r in every) / len(every) if every else None,
        "scenes": len(every),
        "families": {name: {"goal": FAMILIES[name], **summary(rows)} for name, rows in done.items()},
    }
    if interrupted:
        out["interrupted"] = True
    return out
