"""Effects that hold after release: π's follow-through past β never hands back a part it took out of β.

Measured (kitchen_two_right seed 8, door2): the shipped open_door reached β (0.80) and then, run on past
it by the follow-through, turned the door back -- 0.83 to 0.79 in one attempt, 0.83 to 0.62 in another --
while the gripper still held it; releasing and retreating moved it by 0.00. These tests script that π.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_step_retry import _scripted_drawer

from cip_tamp.cip.scripted import HandleFollower
from cip_tamp.scene.conditions import JointFraction, travel_fraction
from cip_tamp.tamp import SkillLibrary, parse_goal
from cip_tamp.tamp.executor import ExecutorConfig
from cip_tamp.tamp.session import RunRequest, execute_goal
from cip_tamp.world import World

TURN = 0.84  # where the scripted π turns back: past β (0.8), short of β + the release margin (0.86)


class TurningBack(HandleFollower):
    """Opens the part and, once it is past ``turn`` of its travel, drives it closed again (π out of the
    distribution it was trained on: its episodes ended at β)."""

    def __init__(self, turn: float) -> None:
        super().__init__(lead=0.01)  # slow enough for the part to turn back before the release margin
        self.turn, self.furthest = turn, 0.0

    def start(self, world: World, part: str, towards: float | None = None) -> None:
        super().start(world, part, towards)
        self.furthest = 0.0

    def __call__(self, observation: np.ndarray | None = None) -> np.ndarray:
        q = self.world.object_joint_state(self.part)[0]
        fraction = travel_fraction(q, self.part_spec.closed, self.part_spec.open)
        self.furthest = max(self.furthest, fraction)
        if fraction >= self.turn:
            self.towards = 0.0
        return super().__call__(observation)


@pytest.mark.slow
def test_a_policy_turning_the_part_back_past_beta_is_stopped_and_the_part_held_where_it_got_furthest():
    config = ExecutorConfig(max_grasps=1, max_replans=0)
    request = RunRequest("drawer", "(open drawer1)", parse_goal("(open drawer1)"), config=config)
    policy = TurningBack(TURN)
    report = execute_goal(request, library=SkillLibrary([_scripted_drawer(policy)]))
    (step,) = report.steps
    (attempt,) = step.attempts
    assert report.success and step.effects_hold, step.detail
    # stopped where π turned back, and the drawer, still held, returned to where it had got furthest
    assert policy.furthest - 0.005 <= attempt.opened_fraction < TURN + 0.02


def test_depth_in_a_band_is_the_distance_to_its_nearest_bound_and_negative_outside():
    assert JointFraction(at_least=0.8).depth(0.85) == pytest.approx(0.05)
    assert JointFraction(at_least=0.8).depth(0.7) == pytest.approx(-0.1)
    assert JointFraction(at_most=0.05).depth(0.0) == pytest.approx(0.05)
    assert JointFraction(0.2, 0.6).depth(0.5) == pytest.approx(0.1)
    assert JointFraction(0.2, 0.6).depth(0.1) == pytest.approx(-0.1)
