"""The one planning path across skills (motion.chain), without the simulator: stitching, lazy home."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from cip_tamp.motion import ArmMotions, PlanningScene, handle_grasp, load_profile, plan_head
from cip_tamp.motion import chain as chain_module
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.scene import load_domain

MOTION = Path(__file__).resolve().parents[1] / "cip_tamp" / "motion"
DOOR = frozenset({"cabinet1/door1", "cabinet1/door1_handle"})


@pytest.fixture(scope="module")
def scene() -> PlanningScene:
    return PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen").sample_scene(0))


@pytest.fixture(scope="module")
def q_grasp(scene) -> np.ndarray:
    """The grasp configuration of a head from home to the closed door's handle."""
    X_WH = scene.link_pose("cabinet1", "door1_handle")
    grasps = [handle_grasp(X_WH, roll, turn) for turn in (0.5, -0.5, 0.25, -0.25) for roll in (0.0, np.pi)]
    return plan_head(scene, np.array(scene.robot.spec.home), grasps, load_profile(), DOOR, seed=0).q_grasp


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    return names | {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}


def test_motion_imports_nothing_from_the_simulator_or_the_controller():
    """Planning stands on its own model (so it can drive a real robot): running plans is control's job."""
    offenders = {f"{p.name}: {m}" for p in MOTION.glob("*.py") for m in _imported_modules(p)
                 if m.startswith(("cip_tamp.world", "cip_tamp.control", "pybullet"))}
    assert not offenders


def test_a_retreat_plans_no_transit_home_until_the_arm_is_sent_home(scene, q_grasp, monkeypatch):
    """The next skill's head plans on from the retreat's end, so a transit home planned with every
    tail was thrown away; it is planned from the retreat's end (with the tail's seed) when asked."""
    home = np.array(scene.robot.spec.home)
    queries = []
    real = chain_module.plan_joint_path

    def recorded(scene_, q_start, q_goal, profile, seed=0):
        queries.append((np.array(q_start), np.array(q_goal), seed))
        return real(scene_, q_start, q_goal, profile, seed)

    monkeypatch.setattr(chain_module, "plan_joint_path", recorded)
    motions = ArmMotions(scene, load_profile())
    retreat = motions.retreat(q_grasp, DOOR, seed=7)
    assert queries == [] and motions.last_retreat is not None
    assert np.array_equal(retreat.waypoints[0], q_grasp)
    tracked = retreat.waypoints[-1] + 0.003  # the tracker ends within mm of the planned end
    transit = motions.home(tracked, seed=0)
    ((start, goal, seed),) = queries
    assert np.array_equal(start, retreat.waypoints[-1]) and np.allclose(goal, home) and seed == 7
    assert np.allclose(transit.waypoints[-1], home) and motions.last_retreat is None


def test_an_arm_far_from_the_retreat_end_plans_from_where_it_is(scene, q_grasp):
    """After a compliant back-off or a push the arm is not where the retreat was planned to end."""
    motions = ArmMotions(scene, load_profile())
    motions.retreat(q_grasp, DOOR, seed=0)
    elsewhere = np.array(scene.robot.spec.home) + 0.02
    transit = motions.home(elsewhere, seed=0)
    assert np.array_equal(transit.waypoints[0], elsewhere)


def test_the_arm_sent_home_parks_beside_a_door_opened_into_its_home_posture():
    """kitchen_side_by_side: cabinet2's door, opened to where its skill leaves it, swings its handle through
    the Panda's hand at home. The executor sends the arm home after the last skill (and to recover): it
    ends at the free configuration nearest home, not with a refused transit that leaves it at the door."""
    scene = PlanningScene(RobotModel(load_robot_spec("panda")), load_domain("kitchen_side_by_side").sample_scene(0),
                          joint_positions={"cabinet1": {"door1_hinge": 1.576, "drawer1_slide": 0.215},
                                           "cabinet2": {"door2_hinge": 1.576, "drawer2_slide": 0.215}})
    home = np.array(scene.robot.spec.home)
    assert not scene.is_free(home)
    motions = ArmMotions(scene, load_profile())
    transit = motions.home(home + np.array([0.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0]), seed=3)  # free: drawn back
    park = transit.waypoints[-1]
    assert scene.is_free(park) and 0 < np.max(np.abs(park - home)) <= 0.35
    assert np.array_equal(chain_module.home_configuration(scene), park)  # where every transit home ends
