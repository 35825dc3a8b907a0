"""Task planning over skills: the skill library, the PDDL domain, grounding from the world, planning."""

from cip_tamp.tamp.domain import PlanningDomain, PredicateTest, load_planning_domain
from cip_tamp.tamp.goals import GoalError, parse_goal, read_problem_file
from cip_tamp.tamp.grounding import ArticulatedObject, GroundedState, WorldSnapshot, WorldView, ground
from cip_tamp.tamp.library import DuplicateSkillError, SkillLibrary
from cip_tamp.tamp.planner import (
    MissingSkillError,
    Plan,
    PlanningError,
    PlanStep,
    TaskPlannerProfile,
    UnreachableGoalError,
    load_task_profile,
    plan_task,
)

__all__ = [
    "ArticulatedObject", "DuplicateSkillError", "GoalError", "GroundedState", "MissingSkillError", "Plan",
    "PlanStep", "PlanningDomain", "PlanningError", "PredicateTest", "SkillLibrary", "TaskPlannerProfile",
    "UnreachableGoalError", "WorldSnapshot", "WorldView", "ground", "load_planning_domain",
    "load_task_profile", "parse_goal", "plan_task", "read_problem_file",
]
