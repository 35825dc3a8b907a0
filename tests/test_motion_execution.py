"""Plans executed in PyBullet through the joint-impedance tracker: a head then tail round trip."""

from __future__ import annotations

import numpy as np
import pytest

from cip_tamp.control import ControlLoop
from cip_tamp.motion import PlanningScene, handle_grasp, load_profile, plan_head, plan_tail
from cip_tamp.motion.execute import execute_head, execute_tail
from cip_tamp.robot import RobotModel
from cip_tamp.world import World


@pytest.mark.parametrize("door", [0.0, 1.4])
def test_head_then_tail_round_trip_never_touches_the_cabinet(door):
    world = World.from_domain("kitchen", seed=0)
    try:
        world.set_object_joint("door1", door)
        home = np.array(world.robot.spec.home)
        loop = ControlLoop(world)
        robot = RobotModel(world.robot.spec)
        ps = PlanningScene(robot, world.scene)
        ps.sync({name: obj.joint_positions() for name, obj in world.objects.items()})
        profile = load_profile()
        X_WH = ps.link_pose("cabinet1", "door1_handle")
        grasps = [handle_grasp(X_WH, roll, np.radians(tilt)) for tilt in (15.0, -15.0) for roll in (0.0, np.pi)]
        head = plan_head(ps, world.arm_state()[0], grasps, profile, seed=0)
        reports = execute_head(loop, head)
        assert np.linalg.norm(world.proprioception().X_WT.translation - head.X_WG.translation) < 0.005
        tail = plan_tail(ps, world.arm_state()[0], profile, seed=0)
        reports += execute_tail(loop, tail)
        for r in reports:
            assert r.max_tracking_error < 0.05 and r.final_error < 0.005, r
            if r.phase == "transit":  # outside approach and contact: no touch at all
                assert not r.touches, r
        assert np.max(np.abs(world.arm_state()[0] - home)) < 0.005
    finally:
        world.close()
