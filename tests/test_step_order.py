"""The order a plan's steps run in: the planner's, except a step that the parts opened before it would
block goes first where the plan's preconditions allow (tamp/step_order.py)."""

from __future__ import annotations

from cip_tamp.cip.spec import PddlAction
from cip_tamp.tamp import parse_goal
from cip_tamp.tamp.grounding import GroundedState
from cip_tamp.tamp.planner import PlanStep
from cip_tamp.tamp.step_order import ordered

OPEN_DOOR = PddlAction(parameters={"o": "door"}, precondition=("(not (open ?o))",), add=("(open ?o)",))
OPEN_DRAWER = PddlAction(parameters={"o": "drawer"}, precondition=("(not (open ?o))", "(open door1)"),
                         add=("(open ?o)",))
STATE = GroundedState({"door1": "door", "door2": "door", "drawer1": "drawer"}, frozenset(),
                      {"door": "object", "drawer": "object"})
GOAL = parse_goal("(and (open door1) (open door2) (open drawer1))")


def _step(skill: str, part: str) -> PlanStep:
    return PlanStep(skill, (part,), {"o": part})


def _action(step: PlanStep) -> PddlAction:
    return OPEN_DOOR if step.skill == "open_door" else OPEN_DRAWER


PLAN = [_step("open_door", "door2"), _step("open_door", "door1"), _step("open_drawer", "drawer1")]


def _names(steps: list[PlanStep]) -> list[str]:
    return [s.objects[0] for s in steps]


def test_a_step_blocked_by_a_part_opened_before_it_goes_first():
    asked = []

    def door1_blocked_behind_door2(step: PlanStep, before) -> bool:
        asked.append((step.objects[0], _names(before)))
        return step.objects[0] == "door1" and "door2" in _names(before)

    assert _names(ordered(PLAN, STATE, GOAL, _action, door1_blocked_behind_door2)) == ["door1", "door2", "drawer1"]
    assert ("door2", []) in asked  # the planner's first step was asked about, and was not blocked


def test_the_planners_order_stays_when_nothing_is_blocked_or_every_choice_is():
    assert ordered(PLAN, STATE, GOAL, _action, lambda step, before: False) == PLAN
    assert ordered(PLAN, STATE, GOAL, _action, lambda step, before: True) == PLAN


def test_a_step_is_never_moved_before_its_preconditions_hold():
    """drawer1 needs door1 open: blocked or not, the drawer cannot go first."""
    plan = [_step("open_door", "door1"), _step("open_drawer", "drawer1"), _step("open_door", "door2")]
    drawer_first = ordered(plan, STATE, GOAL, _action, lambda step, before: step.skill == "open_door" and bool(before))
    assert _names(drawer_first) == ["door1", "drawer1", "door2"]
