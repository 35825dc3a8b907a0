"""Engines reached through unified-planning's ``OneshotPlanner`` (pyperplan): imported only when one runs.

Why lazily: importing UP's engine stack costs over a second (ConfigSpace → scipy.stats); the default
engine, Fast Downward, runs without it (:mod:`cip_tamp.tamp.fast_downward`), so only a fallback pays.
They read the same PDDL text Fast Downward is given (:func:`~cip_tamp.tamp.pddl_task.write_task`),
so there is one translation of skills into a planning task. An engine that cannot read the problem's
features (pyperplan has no quantifiers or negative conditions) gets it compiled down first.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable

from unified_planning.engines import CompilationKind, PlanGenerationResultStatus
from unified_planning.engines.results import POSITIVE_OUTCOMES
from unified_planning.exceptions import UPException
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import Compiler, OneshotPlanner, get_environment

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import Formula
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.answer import EngineAnswer
from cip_tamp.tamp.grounding import GroundedState
from cip_tamp.tamp.pddl_task import write_task

get_environment().credits_stream = None  # unified-planning would print a banner on stdout

# What a STRIPS-only engine needs removed, in an order in which each step's output suits the next.
_DOWN_TO_STRIPS = (CompilationKind.QUANTIFIERS_REMOVING, CompilationKind.CONDITIONAL_EFFECTS_REMOVING,
                   CompilationKind.DISJUNCTIVE_CONDITIONS_REMOVING, CompilationKind.NEGATIVE_CONDITIONS_REMOVING)


def solve(engine: str, domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState, goal: Formula,
          timeout_s: float) -> EngineAnswer:
    """One attempt of the UP engine called ``engine`` on the task."""
    task = write_task(domain, skills, state, goal)
    problem = PDDLReader().parse_problem_string(task.domain, task.problem)
    factory = get_environment().factory
    try:
        supported = factory.engine(engine).supports(problem.kind)
    except UPException as err:
        return EngineAnswer(None, f"{engine}: not available ({type(err).__name__})")
    compiled = None
    if not supported:
        with Compiler(problem_kind=problem.kind, compilation_kinds=list(_DOWN_TO_STRIPS)) as compiler:
            compiled = compiler.compile(problem)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*does not support timeout")
            with OneshotPlanner(name=engine) as planner:
                result = planner.solve(compiled.problem if compiled else problem, timeout=timeout_s)
    except UPException as err:
        reason = " ".join(str(err).split())  # engines' messages can span lines; errors here are one line
        return EngineAnswer(None, f"{engine}: failed ({type(err).__name__}: {reason})")
    if result.status in POSITIVE_OUTCOMES:
        actions = result.plan.actions
        if compiled is not None:
            actions = [compiled.map_back_action_instance(a) for a in actions]
        steps = tuple((task.original[a.action.name], tuple(task.original[str(p)] for p in a.actual_parameters))
                      for a in actions)
        return EngineAnswer(steps, f"{engine}: {result.status.name}")
    return EngineAnswer(None, f"{engine}: {result.status.name}",
                        proven=result.status == PlanGenerationResultStatus.UNSOLVABLE_PROVEN)
