"""The order a plan's steps run in: the planner's, except a step that the parts opened before it would
block goes first where the plan's preconditions allow (tamp/step_order.py)."""

from __future__ import annotations

import pytest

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


# kitchen_three scene 8 (docs/scenes.md): door2, opened first as the task planner orders it, stands in the
# arm's way as it pulls door1 open -- every grasp stuck, twice; opened after door1 it is in no one's way.
def _door_skill():
    import dataclasses

    from cip_tamp.cip.initiation import GraspInitiationSet
    from cip_tamp.tamp import SkillLibrary

    skill = SkillLibrary.load().get("open_door")
    return dataclasses.replace(skill, initiation=GraspInitiationSet.from_dict(skill.initiation_data))


@pytest.mark.slow
def test_a_door_opened_beside_another_blocks_its_pull_and_is_ordered_after_it(panda):
    from cip_tamp.motion import PlanningScene, load_profile
    from cip_tamp.scene import load_domain
    from cip_tamp.tamp.plan_geometry import PlanGeometry
    from cip_tamp.tamp.travel_reach import follows_free

    profile = load_profile("default")
    scene = PlanningScene(panda, load_domain("kitchen_three").sample_scene(8), profile.collision)
    closed = {name: dict(q) for name, q in scene.joint_positions.items()}
    door = _door_skill()
    assert follows_free(scene, door, "door1")
    door2 = scene.scene.part("door2")[1]
    scene.sync({"cabinet2": {door2.joint: door2.closed + 0.8 * (door2.open - door2.closed)}})
    assert not follows_free(scene, door, "door1")  # the opened door2 is an obstacle to door1's pull
    assert follows_free(scene, door, "door2") and scene.joint_positions["cabinet2"][door2.joint] > 1.0

    geometry = PlanGeometry(scene, profile, lambda s: (door, s.objects[0]), lambda: scene.sync(closed))
    doors = [_step("open_door", f"door{k}") for k in (3, 2, 1)]
    state = GroundedState({f"door{k}": "door" for k in (1, 2, 3)}, frozenset(), {"door": "object"})
    goal = parse_goal("(and (open door1) (open door2) (open door3))")
    assert _names(ordered(doors, state, goal, _action, geometry.blocked)) == ["door3", "door1", "door2"]
    assert scene.joint_positions == closed  # the checks put the scene back as the world is


@pytest.mark.slow
def test_a_drawer_the_executors_ranking_reaches_is_not_counted_blocked(panda):
    """kitchen_stacked scene 0, door1 open: the executor's ranking reaches open_drawer's grasps 7 and 10
    (and opened drawer1 with 10), but the step order's check took each grasp's first IK solution alone,
    where the fingers touch the drawer's front, and counted drawer1 blocked whatever came before it."""
    import dataclasses

    from cip_tamp.cip.initiation import GraspInitiationSet
    from cip_tamp.motion import PlanningScene, load_profile
    from cip_tamp.scene import load_domain
    from cip_tamp.tamp import SkillLibrary
    from cip_tamp.tamp.grasp_choice import approach_free
    from cip_tamp.tamp.travel_reach import planned_positions

    profile = load_profile("default")
    scene = PlanningScene(panda, load_domain("kitchen_stacked").sample_scene(0), profile.collision)
    drawer = SkillLibrary.load().get("open_drawer")
    drawer = dataclasses.replace(drawer, initiation=GraspInitiationSet.from_dict(drawer.initiation_data))
    scene.sync(planned_positions(scene, [(_door_skill(), "door1")]))
    assert approach_free(scene, profile, drawer, "drawer1")
