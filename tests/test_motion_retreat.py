"""Retreats from where a skill leaves the arm (motion.approach's straight line), without the simulator.

The configurations are releases the executor met: recorded from executed kitchen runs (the door skill
turns the wrist towards its limit while the door swings) and from ``bench motion``'s multi-cabinet chains.
"""

from __future__ import annotations

import numpy as np
import pytest

from cip_tamp.motion import ApproachBlocked, ArmMotions, PlanningScene, load_profile
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.scene import load_domain

DOOR = frozenset({"cabinet1/door1", "cabinet1/door1_handle"})


@pytest.fixture(scope="module")
def opened() -> PlanningScene:
    """Kitchen scene 0 with its door where the door skill left it in an executed run."""
    return PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen").sample_scene(0),
                         joint_positions={"cabinet1": {"door1_hinge": 1.63}})


@pytest.mark.parametrize("q_release", [[0.26, -0.88, -1.11, -2.15, -2.51, 3.55, 2.06],
                                       [0.10, -0.93, -1.03, -2.23, -2.54, 3.48, 2.13]])
def test_a_retreat_starts_from_a_release_inside_the_joint_limit_margin(opened, q_release):
    """π stopped with joint 6 within the 0.32 rad margin of its limit (0.20 and 0.27 rad): the retreat
    is planned, and moves that joint no nearer its limit than it started (σ would block that)."""
    q = np.array(q_release)
    profile = load_profile()
    assert q[5] > opened.robot.upper[5] - profile.joint_limit_margin and not opened.colliding_pairs(q, DOOR)
    motions = ArmMotions(opened, profile)
    trajectory = motions.retreat(q, DOOR, seed=0)
    assert np.all(trajectory.waypoints[:, 5] <= q[5] + 1e-9)
    back = opened.robot.forward_kinematics(q).translation - opened.robot.forward_kinematics(
        motions.last_retreat.q_end).translation
    assert np.linalg.norm(back) == pytest.approx(profile.approach.retreat_distance, abs=1e-3)


def test_a_retreat_ends_clear_of_the_part_it_let_go_of():
    """The door skill's grasp slipped on the swing (``bench motion``'s kitchen_three scene 1, every door
    at its stop): the fingers may brush the door leaving it, but a retreat that ends still touching it
    leaves the next head a start in collision -- the executor's stitched head and its transit home then
    both fail. The retreat ends free, or fails (and the executor backs off compliantly)."""
    scene = PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen_three").sample_scene(1),
                          joint_positions={f"cabinet{i}": {f"door{i}_hinge": 1.576} for i in (1, 2, 3)})
    q = np.array([-1.639, 1.383, 2.144, -0.58, -0.326, 0.724, -0.419])
    assert not scene.colliding_pairs(q, DOOR)
    motions = ArmMotions(scene, load_profile())
    try:
        motions.retreat(q, DOOR, seed=201)
    except ApproachBlocked:
        assert motions.last_retreat is None
    else:
        assert scene.is_free(motions.last_retreat.q_end)


def test_a_drawer_retreat_near_the_elbow_limit_turns_about_the_closing_axis():
    """A drawer pulled out of a low cabinet (``bench motion``'s kitchen_three scene 0, drawer2 at its stop)
    leaves the elbow 0.33 rad from its limit: backing off with the hand's orientation fixed, or turned
    about the bar, folds the elbow into the margin at the first centimetre. Pitching the hand about the
    closing axis (the bar stays between the open fingers) lets the wrist take the motion instead."""
    scene = PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen_three").sample_scene(0),
                          joint_positions={"cabinet2": {"door2_hinge": 1.576, "drawer2_slide": 0.215},
                                           "cabinet3": {"door3_hinge": 1.576, "drawer3_slide": 0.215}})
    drawer = frozenset({"cabinet2/drawer2", "cabinet2/drawer2_handle"})
    q = np.array([0.023, -0.766, -0.008, -2.738, -0.048, 3.243, 0.826])
    profile = load_profile()
    assert not scene.colliding_pairs(q, drawer) and q[3] < scene.robot.lower[3] + profile.joint_limit_margin + 0.02
    motions = ArmMotions(scene, profile)
    trajectory = motions.retreat(q, drawer, seed=300)
    q_end = motions.last_retreat.q_end
    assert scene.is_free(q_end) and np.all(trajectory.waypoints[:, 3] >= min(q[3], -3.0718 + 0.32) - 1e-9)
    back = scene.robot.forward_kinematics(q).translation - scene.robot.forward_kinematics(q_end).translation
    assert np.linalg.norm(back) == pytest.approx(profile.approach.retreat_distance, abs=1e-3)


def test_a_retreat_the_full_distance_would_drive_into_a_limit_backs_off_as_far_as_it_clears_the_handle():
    """``bench motion``'s kitchen_three scene 1, door1 released at its stop: every 10 cm line (straight or
    turned) and the 5 cm straight one run a wrist joint into the limit margin part-way; 3 cm clears
    the handle. The retreat falls back to the profile's shorter distances, and still ends free."""
    scene = PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen_three").sample_scene(1),
                          joint_positions={"cabinet1": {"door1_hinge": 1.576},
                                           "cabinet2": {"door2_hinge": 1.576, "drawer2_slide": 0.215},
                                           "cabinet3": {"door3_hinge": 1.576, "drawer3_slide": 0.215}})
    q = np.array([-1.607, 0.222, 0.931, -1.663, -2.025, 3.484, 2.539])
    profile = load_profile()
    assert not scene.colliding_pairs(q, DOOR) and profile.approach.retreat_distances[0] == 0.10
    motions = ArmMotions(scene, profile)
    motions.retreat(q, DOOR, seed=401)
    q_end = motions.last_retreat.q_end
    back = scene.robot.forward_kinematics(q).translation - scene.robot.forward_kinematics(q_end).translation
    assert scene.is_free(q_end) and np.linalg.norm(back) == pytest.approx(min(profile.approach.retreat_distances),
                                                                          abs=1e-3)
