"""Plans executed in PyBullet through control's joint-impedance tracker: head then tail, and stitching."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.control import ControlLoop, ExecutionReport, execute, execute_all, open_gripper
from cip_tamp.motion import ArmMotions, PlanningScene, handle_grasp, load_profile, plan_head
from cip_tamp.robot import RobotModel
from cip_tamp.world import World


def _grasps(X_WH: pin.SE3) -> list[pin.SE3]:
    return [handle_grasp(X_WH, roll, turn) for turn in (0.5, -0.5, 0.25, -0.25) for roll in (0.0, np.pi)]


def _touchable(part: str) -> frozenset[str]:
    return frozenset({f"cabinet1/{part}", f"cabinet1/{part}_handle"})


def _check(reports: list[ExecutionReport]) -> None:
    for r in reports:
        assert r.max_tracking_error < 0.05, r
        if r.phase == "transit":  # outside approach and contact: no touch at all, and on target
            assert not r.touches and r.final_error < 0.005, r
        elif not r.touches:
            assert r.final_error < 0.005, r


def sync_from_world(scene: PlanningScene, world: World) -> None:
    scene.sync({name: obj.joint_positions() for name, obj in world.objects.items()})


@pytest.fixture
def kitchen():
    world = World.from_domain("kitchen", seed=0)
    yield world, ControlLoop(world), PlanningScene(RobotModel(world.robot.spec), world.scene), load_profile()
    world.close()


@pytest.mark.parametrize("door", [0.0, 1.466])
def test_head_then_tail_round_trip_never_touches_the_cabinet(kitchen, door):
    world, loop, ps, profile = kitchen
    world.set_object_joint("door1", door)
    loop.reset()
    sync_from_world(ps, world)
    assert ps.joint_positions["cabinet1"]["door1_hinge"] == pytest.approx(door)
    head = plan_head(ps, world.arm_state()[0], _grasps(ps.link_pose("cabinet1", "door1_handle")), profile,
                     _touchable("door1"), seed=0)
    reports = execute_all(loop, head.segments())
    assert np.linalg.norm(world.proprioception().X_WT.translation - head.X_WG.translation) < 0.005
    motions = ArmMotions(ps, profile)
    retreat = motions.retreat(world.arm_state()[0], _touchable("door1"), seed=0)
    reports += [open_gripper(loop), execute(loop, retreat, "retreat")]
    reports.append(execute(loop, motions.home(world.arm_state()[0], seed=0), "transit"))
    _check(reports)
    assert np.max(np.abs(world.arm_state()[0] - np.array(world.robot.spec.home))) < 0.005


def test_tail_stitches_into_the_next_head(kitchen):
    world, loop, ps, profile = kitchen
    world.set_object_joint("door1", 1.466)
    loop.reset()
    sync_from_world(ps, world)
    head = plan_head(ps, world.arm_state()[0], _grasps(ps.link_pose("cabinet1", "door1_handle")), profile,
                     _touchable("door1"), seed=0)
    reports = execute_all(loop, head.segments())
    drawer = _grasps(ps.link_pose("cabinet1", "drawer1_handle"))
    motions = ArmMotions(ps, profile)
    retreat = motions.retreat(world.arm_state()[0], _touchable("door1"), seed=0)
    reports += [open_gripper(loop), execute(loop, retreat, "retreat")]
    # the executor's stitching: the next head is planned after the retreat ran, yet from its planned end
    next_head = motions.head(world.arm_state()[0], drawer, _touchable("drawer1"), seed=0)
    assert np.array_equal(next_head.transit.waypoints[0], retreat.waypoints[-1])
    assert np.allclose(next_head.transit.waypoints[-1], next_head.q_pregrasp)
    reports += execute_all(loop, next_head.segments())
    _check(reports)
    # an oblique grasp of the drawer's bar (3 cm standoff) presses a fingertip on the drawer front
    assert np.linalg.norm(world.proprioception().X_WT.translation - next_head.X_WG.translation) < 0.01


def test_the_hand_closes_again_after_a_tail_opened_it(kitchen):
    """A tail opens the hand through Γ, so the next grasp's close is not skipped as already sent."""
    world, loop, _, _ = kitchen
    close = np.zeros(13)
    close[12] = 1.0
    for action, width in ((close, 0.01), (None, 0.07), (close, 0.01)):
        if action is None:
            open_gripper(loop)
        else:
            for _ in range(10):
                loop.step(action)
        measured = world.proprioception().gripper_width
        assert measured < width if width < 0.05 else measured > width, (action, measured)
