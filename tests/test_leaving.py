"""Leaving a part where no retreat can be planned touches nothing but that part (tamp/leaving.py)."""

from __future__ import annotations

import numpy as np
import pytest

from cip_tamp.control import execute
from cip_tamp.control.execution import Hold
from cip_tamp.tamp import SkillLibrary, load_planning_domain
from cip_tamp.tamp.executor import Executor
from cip_tamp.tamp.leaving import back_off_distance, touching
from cip_tamp.world import World

# kitchen_three seed 1, recorded where open_door had opened door2 (to 0.87 of its travel) and the hand,
# still closed on the handle, was to let go: the straight retreat is blocked by the neighbouring cabinet's
# open door1 (the forearm meets it 3 cm back); the compliant back-off drove the forearm into it.
ARM = [-1.77891, 1.26248, 1.94692, -1.50518, 0.22935, 0.8697, -0.54086]
GRIPPER_WIDTH = 0.025
JOINTS = {"cabinet1": {"door1_hinge": 1.47324}, "cabinet2": {"door2_hinge": 1.59113},
          "cabinet3": {"door3_hinge": 1.65166, "drawer3_slide": 0.22784}}
LET_GO = frozenset({"cabinet2/door2", "cabinet2/door2_handle"})


def _world_as_recorded(world: World) -> None:
    for name, joints in JOINTS.items():
        for joint, value in joints.items():
            world.objects[name].set_joint(joint, value)
    world.set_arm_positions(np.array(ARM), GRIPPER_WIDTH)


@pytest.mark.slow
def test_leaving_a_door_with_no_planned_retreat_does_not_brush_the_neighbouring_open_door():
    with World.from_domain("kitchen_three", seed=1) as world:
        _world_as_recorded(world)
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen_three"), seed=1)
        executor._released = LET_GO
        executor._retreat(LET_GO, 301)
        executor._go_home(301)  # the arm is freed first; whether home is then planned in time is not the point
        assert executor._touches == []
        assert world.object_joint_state("door1")[0] == pytest.approx(JOINTS["cabinet1"]["door1_hinge"], abs=0.02)


def test_no_back_off_where_every_line_back_meets_another_part():
    with World.from_domain("kitchen_three", seed=1) as world:
        _world_as_recorded(world)
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen_three"), seed=1)
        executor._sync()
        q = world.arm_state()[0]
        assert back_off_distance(executor.planning_scene, q, executor.profile, LET_GO) == 0.0
        # the same line with door1 allowed is clear: it is door1, not the arm's reach, that stops it
        assert back_off_distance(executor.planning_scene, q, executor.profile, LET_GO | {"cabinet1/door1"}) > 0.0



# kitchen seed 0, recorded where the drawer skill left the arm: forearm and wrist against the door it had
# pushed to its stop while pulling (π's own contact), the drawer open at 0.81 of its travel.
ARM_AGAINST_THE_OPEN_DOOR = [0.9011, 0.9963, -2.3372, -2.3188, 1.868, 0.8186, -0.3773]


@pytest.mark.slow
def test_a_recovery_leaving_what_the_skill_left_the_arm_touching_reports_no_contact():
    """The arm is freed off the door it rests on; it came to rest there in the skill's own phase, so
    leaving it is no brush -- but touching anything else on the way still would be."""
    with World.from_domain("kitchen", seed=0) as world:
        world.set_object_joint("door1", 1.8237)
        world.set_object_joint("drawer1", 0.203)
        world.set_arm_positions(np.array(ARM_AGAINST_THE_OPEN_DOOR))
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen"))
        execute(executor.loop, Hold(world.arm_state()[0]), "open", settle=0.05)  # held there: in contact
        assert "cabinet1/door1" in touching(world)
        executor._released = frozenset({"cabinet1/drawer1", "cabinet1/drawer1_handle"})  # let go of last
        executor._go_home()  # the arm is freed first; whether home is then planned in time is not the point
        assert np.max(np.abs(world.arm_state()[0] - ARM_AGAINST_THE_OPEN_DOOR)) > 0.02  # it was moved off
        assert executor._touches == []


# kitchen_two_right seed 1, recorded where the arm was to be freed after opening door1 (no retreat could be
# planned: the forearm was against the outer cabinet's open door2): a finger on door1. The move to the
# nearest free configuration, unchecked, swept the wrist into door2.
TWO_RIGHT_ARM = [0.91914, -1.30991, -1.18281, -1.81139, 0.06678, 1.50838, -0.49054]
TWO_RIGHT_JOINTS = {"cabinet1": {"door1_hinge": 1.64277}, "cabinet2": {"door2_hinge": 1.58038, "drawer2_slide": 0.23288}}


def test_the_arm_freed_off_a_door_does_not_sweep_into_the_neighbouring_open_door():
    with World.from_domain("kitchen_two_right", seed=1) as world:
        for name, joints in TWO_RIGHT_JOINTS.items():
            for joint, value in joints.items():
                world.objects[name].set_joint(joint, value)
        world.set_arm_positions(np.array(TWO_RIGHT_ARM), 0.08)
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen_two_right"), seed=1)
        executor._released = frozenset({"cabinet1/door1", "cabinet1/door1_handle"})
        executor._go_home(301)  # the arm is freed first; whether home is then planned in time is not the point
        assert np.max(np.abs(world.arm_state()[0] - TWO_RIGHT_ARM)) > 0.02  # it was moved off
        assert executor._touches == []
