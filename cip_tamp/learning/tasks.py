"""Tasks (which defined skill to learn) and ablations (how much of the CIP machinery helps), as frozen specs.

Why data, not subclasses: the paper's seven ablations differ only in a handful of switches (start at
home or at a grasp, naive or manipulability-ranked IK, σ on or off, UCB over grasps, demonstrations),
so one environment class reads them from :class:`Ablation` and every (task, ablation) pair is an env id.
A task is a skill definition (:mod:`cip_tamp.scene.skill_definitions`, ``domains/<d>/skills.yaml``): the
part, β as a predicate of the domain, the PDDL, the horizon, the grasp family. The ablations stay here:
they are the method, not domain knowledge. Tasks are named by a definition's ``task`` (``door``,
``open_drawer``, ...) or, for any definition, by ``--domain D --skill NAME`` (:func:`resolve_task`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from cip_tamp.errors import ConfigError, UnknownNameError
from cip_tamp.scene.planning_domain import load_planning_domain
from cip_tamp.scene.skill_definitions import SkillDefinition, load_definitions, shipped_definitions
from cip_tamp.schema import require

Task = SkillDefinition  # what the learning layer trains: one checked skill definition


def open_fraction(domain: str) -> float:
    """The fraction of travel at which ``domain`` grounds ``(open ?o)``, read by the planner's own loader."""
    planning = load_planning_domain(domain)
    test = planning.tests.get("open")
    where = f"{planning.source}/predicates.yaml"
    require(test is not None and test.joint is not None and test.joint.at_least is not None, "open",
            f"{where}: expected 'open: {{joint: {{at_least: ...}}}}'")
    return float(test.joint.at_least)


Start = Literal["home", "grasp"]


@dataclass(frozen=True)
class Ablation:
    """The paper's ablation switches (Fig. 3): each adds one component to the previous."""

    name: str
    start: Start  # home: learn reaching and grasping too; grasp: the head brings the hand to a grasp
    ranked_ik: bool = False  # manipulability × joint-limit ranking of IK solutions (MV)
    safety: bool = False  # the safety envelope σ
    ucb: bool = False  # UCB over grasp candidates (initiation set) instead of uniform choice
    demos: int = 0  # scripted-expert demonstrations for BC + Q-filter

    def __post_init__(self) -> None:
        require(self.demos >= 0, "demos", "expected a non-negative number of demonstrations")
        require(self.start == "grasp" or not (self.ranked_ik or self.ucb), "start",
                "IK ranking and UCB need a grasp start")


def by_task(definitions: Iterable[Task]) -> dict[str, Task]:
    """Definitions by their task name, which must be unique: it is the env id and ``--task``."""
    named: dict[str, Task] = {}
    for d in definitions:
        if d.task in named:
            raise ConfigError(f"{d.source} ({d.name})", "task", f"'{d.task}' is also the task of "
                                                             f"{named[d.task].name} in {named[d.task].source}")
        named[d.task] = d
    return named


TASKS: dict[str, Task] = by_task(shipped_definitions())  # the shipped domains' definitions

ABLATIONS: dict[str, Ablation] = {a.name: a for a in (
    Ablation("e2e", "home"),
    Ablation("head", "grasp"),
    Ablation("safety", "grasp", safety=True),
    Ablation("mv", "grasp", ranked_ik=True, safety=True),
    Ablation("cip", "grasp", ranked_ik=True, safety=True, ucb=True),
    Ablation("cip_bc", "grasp", ranked_ik=True, safety=True, ucb=True, demos=10),
    Ablation("e2e_bc", "home", demos=10),
)}


def task(name: str | Task) -> Task:
    if isinstance(name, SkillDefinition):
        return name
    if name not in TASKS:
        raise UnknownNameError("task", name, list(TASKS))
    return TASKS[name]


def resolve_task(name: str, domain: str = "", skill: str = "", definitions: str | Path = "") -> Task:
    """``--task NAME``, or ``--domain D --skill NAME`` from D's ``skills.yaml`` or the file ``definitions``."""
    if not skill:
        require(not domain and not definitions, "skill", "--domain and --definitions need --skill NAME")
        return task(name)
    require(bool(domain), "domain", "--skill needs --domain D (the domain the skill is defined in)")
    defined = load_definitions(domain, definitions or None)
    if skill not in defined:
        raise UnknownNameError(f"skill of domain '{domain}'", skill, list(defined))
    return defined[skill]


def ablation(name: str) -> Ablation:
    if name not in ABLATIONS:
        raise UnknownNameError("ablation", name, list(ABLATIONS))
    return ABLATIONS[name]
