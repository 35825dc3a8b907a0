"""Task planning over skills: the skill library, the PDDL domain, grounding from the world, planning.

Each name is imported from its module when first used (PEP 562 ``__getattr__``): the skill library
and goal parsing need neither the planner nor unified-planning, whose engines (and their ConfigSpace ->
scipy.stats) would be most of a command's start-up; planning with Fast Downward needs no unified-planning
either (only a pyperplan fallback imports it).
"""

from __future__ import annotations

import importlib
from typing import Any

_MODULE_OF = {
    # the planning domain sits below learning and tamp, which share it (cip_tamp.scene.planning_domain)
    **dict.fromkeys(("PlanningDomain", "PredicateTest", "load_planning_domain"), "cip_tamp.scene.planning_domain"),
    **dict.fromkeys(("GoalError", "parse_goal", "read_problem_file"), "goals"),
    **dict.fromkeys(("ArticulatedObject", "GroundedState", "WorldSnapshot", "WorldView", "ground"), "grounding"),
    **dict.fromkeys(("DuplicateSkillError", "SkillLibrary"), "library"),
    **dict.fromkeys(("MissingSkillError", "Plan", "PlanningError", "PlanStep", "TaskPlannerProfile",
                     "UnreachableGoalError", "load_task_profile", "plan_task"), "planner"),
}

__all__ = [  # the keys of _MODULE_OF (a test checks)
    "ArticulatedObject", "DuplicateSkillError", "GoalError", "GroundedState", "MissingSkillError", "Plan",
    "PlanStep", "PlanningDomain", "PlanningError", "PredicateTest", "SkillLibrary", "TaskPlannerProfile",
    "UnreachableGoalError", "WorldSnapshot", "WorldView", "ground", "load_planning_domain",
    "load_task_profile", "parse_goal", "plan_task", "read_problem_file",
]


def __getattr__(name: str) -> Any:
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module = _MODULE_OF[name]
    value = getattr(importlib.import_module(module if "." in module else f"{__name__}.{module}"), name)
    globals()[name] = value  # looked up once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
