"""Task planning: ground the world, check the goal, compile the skills, and solve.

Engines are tried in the order the profile (``planner/task.yaml``) lists -- Fast Downward first (run as
a program on PDDL text, :mod:`cip_tamp.tamp.fast_downward`), pyperplan as the fallback (through
unified-planning, :mod:`cip_tamp.tamp.up_engines`, which compiles the problem down for it); an engine
that is missing, errors or times out hands over to the next. "No plan" is always explained: a missing
skill, which goal facts no skill sequence reaches, that the goal contradicts itself, or (if each fact is
reachable alone) that they are not reachable together.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from cip_tamp.cip.interface import CIP
from cip_tamp.errors import CipTampError
from cip_tamp.paths import data_dir
from cip_tamp.pddl import Formula
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.schema import load_yaml, require
from cip_tamp.tamp import fast_downward
from cip_tamp.tamp.answer import EngineAnswer
from cip_tamp.tamp.checks import check_formula, check_skill, contradicts_itself
from cip_tamp.tamp.grounding import GroundedState, WorldView, ground
from cip_tamp.tamp.reachability import skills_adding, unreachable_goals

Engine = Literal["fast-downward", "fast-downward-opt", "pyperplan", "pyperplan-opt"]


@dataclass(frozen=True)
class TaskPlannerProfile:
    """``planner/task.yaml``: engines in the order tried, and a time budget per engine."""

    engines: tuple[Engine, ...] = ("fast-downward", "pyperplan")
    timeout_s: float = 30.0
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        require(len(self.engines) >= 1, "engines", "list at least one engine")
        require(self.timeout_s > 0, "timeout_s", f"expected a positive time in seconds, got {self.timeout_s}")


def load_task_profile(path: Path | str | None = None) -> TaskPlannerProfile:
    """The profile at ``path`` (default ``planner/task.yaml`` in the data folder)."""
    return load_yaml(TaskPlannerProfile, path or data_dir("planner") / "task.yaml")


class PlanningError(CipTampError):
    """No plan: every engine failed (the message lists each engine's outcome)."""


class MissingSkillError(PlanningError):
    """A goal fact that no registered skill adds -- a skill must be trained or registered."""


class UnreachableGoalError(PlanningError):
    """Goal facts that no sequence of the registered skills reaches from the grounded state."""

    def __init__(self, facts: list[str], detail: str) -> None:
        self.facts = facts
        super().__init__(f"no skill sequence reaches the goal: {detail}")


@dataclass(frozen=True)
class PlanStep:
    """One plan step: the skill and its objects, with ``binding`` from parameter names to objects."""

    skill: str
    objects: tuple[str, ...]
    binding: dict[str, str]

    def __str__(self) -> str:
        return " ".join((self.skill, *self.objects))


@dataclass(frozen=True)
class Plan:
    """A plan with what it was made from and how long each phase took."""

    steps: tuple[PlanStep, ...]
    state: GroundedState
    engine: str
    grounding_s: float
    planning_s: float

    def __str__(self) -> str:
        return "\n".join(str(s) for s in self.steps)


def relevant_skills(skills: Iterable[CIP], domain: PlanningDomain) -> list[CIP]:
    """Skills whose parameter types all exist in ``domain``, each fully checked against it (a skill for
    another domain is skipped; a skill for this one with a wrong predicate is an error)."""
    out = []
    for skill in skills:
        if all(t in domain.types for t in skill.spec.pddl.parameters.values()):
            check_skill(skill, domain)
            out.append(skill)
    return out


def _explain_unreachable(domain: PlanningDomain, skills: list[CIP], state: GroundedState, goal: Formula) -> None:
    missing = unreachable_goals(domain, skills, state, goal)
    if not missing:
        return
    names = ", ".join(sorted(s.spec.name for s in skills)) or "none registered"
    for item in missing:
        if item.fact is not None and item.fact[0] not in domain.static_predicates \
                and not skills_adding(skills, domain, item.fact, state.objects):
            raise MissingSkillError(f"missing skill: none of the skills for domain '{domain.name}' "
                                    f"({names}) adds {item.text}; train or register one that does")
    texts = [m.text for m in missing]
    raise UnreachableGoalError(texts, f"unreachable goal fact(s) {', '.join(texts)} from the grounded state "
                                      f"with skills {names}")


def _solve_with(engine: str, domain: PlanningDomain, skills: list[CIP], state: GroundedState, goal: Formula,
                timeout_s: float) -> EngineAnswer:
    """Fast Downward runs as a program; any other engine through unified-planning, imported only then."""
    if engine in fast_downward.SEARCH:
        return fast_downward.solve(engine, domain, skills, state, goal, timeout_s)
    from cip_tamp.tamp import up_engines

    return up_engines.solve(engine, domain, skills, state, goal, timeout_s)


def plan_task(domain: PlanningDomain, skills: Iterable[CIP], world: WorldView, goal: Formula,
              profile: TaskPlannerProfile | None = None) -> Plan:
    """Ground ``world``, check ``goal``, compile the skills and solve; raises a one-line error on failure."""
    profile = profile or load_task_profile()
    start = time.perf_counter()
    state = ground(domain, world)
    grounding_s = time.perf_counter() - start
    check_formula(goal, domain, state.objects, {}, "goal")
    usable = relevant_skills(skills, domain)
    by_name: Mapping[str, CIP] = {s.spec.name: s for s in usable}
    _explain_unreachable(domain, usable, state, goal)
    if contradicts_itself(goal):
        raise UnreachableGoalError([], f"the goal {goal} contradicts itself (it simplifies to false, "
                                       "whatever the state); drop one of the conflicting facts")
    outcomes = []
    for engine in profile.engines:
        answer = _solve_with(engine, domain, usable, state, goal, profile.timeout_s)
        outcomes.append(answer.outcome)
        if answer.steps is not None:
            steps = tuple(PlanStep(skill, objects, dict(zip(by_name[skill].spec.pddl.parameters, objects)))
                          for skill, objects in answer.steps)
            return Plan(steps, state, engine, grounding_s, time.perf_counter() - start - grounding_s)
        if answer.proven:
            raise UnreachableGoalError([], "every goal fact is reachable on its own, but the planner proved "
                                           f"they cannot all hold together ({answer.outcome})")
    raise PlanningError(f"no plan found; {'; '.join(outcomes)}")
