"""The PyBullet world: model/simulator agreement, blocking physics, catch, friction, tactile, cameras."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.robot.model import RobotModel
from cip_tamp.robot.spec import load_robot_spec
from cip_tamp.scene import Scene, SceneObject, build_slide, load_domain
from cip_tamp.scene.handles import HandleSpec
from cip_tamp.scene.mechanisms import SlideSpec
from cip_tamp.world import World

DOMAINS = ["door", "drawer", "kitchen", "lever", "slide"]


def holding(q_ref: np.ndarray):
    """Gravity compensation plus a stiff joint PD: keeps the arm where it was put."""
    model = RobotModel(load_robot_spec("panda"))
    return lambda q, dq: model.gravity(q) + 200.0 * (q_ref - q) - 20.0 * dq


@pytest.fixture()
def fresh(kitchen_world):
    kitchen_world.reset()
    return kitchen_world


def pull(world: World, part: str, newtons: float, seconds: float) -> None:
    """Pull a part's handle straight out of its object (object -x) for ``seconds``."""
    obj, pt = world.scene.part(part)
    force = obj.X_WO.rotation @ np.array([-newtons, 0.0, 0.0])
    for _ in range(int(seconds * world.config.physics_hz)):
        world.apply_force(obj.name, pt.handle_link, force, world.link_pose(obj.name, pt.handle_link).translation)
        world.step_physics()


@pytest.mark.parametrize("name", DOMAINS)
def test_generated_link_poses_match_pybullet(name):
    with World.from_domain(name, seed=2) as world:
        rng = np.random.default_rng(0)
        for obj in world.scene.objects:
            sim = world.object(obj.name)
            for _ in range(3):
                q = {j.name: rng.uniform(j.lower, j.upper) for j in obj.articulation.movable_joints}
                for joint, v in q.items():
                    sim.set_joint(joint, v)
                for link, X_WL in obj.link_poses(q).items():
                    X_sim = sim.link_pose(link)
                    assert np.abs(X_sim.translation - X_WL.translation).max() < 1e-6, link
                    assert np.abs(X_sim.rotation - X_WL.rotation).max() < 1e-6, link


def test_robot_joints_are_mapped_by_name(kitchen_world):
    spec = load_robot_spec("panda")
    q = np.array(spec.home) + 0.1
    kitchen_world.set_arm_positions(q)
    assert np.allclose(kitchen_world.arm_state()[0], q)
    assert kitchen_world.robot.index.link_names[kitchen_world.robot.tcp] == spec.tcp_frame
    kitchen_world.reset()


def test_closed_door_blocks_the_drawer_and_the_catch_holds_it(fresh):
    pull(fresh, "drawer1", 40.0, 2.0)
    drawer, _ = fresh.object_joint_state("drawer1")
    door, _ = fresh.object_joint_state("door1")
    assert drawer < 0.01  # only the 7 mm gap to the door
    assert abs(door) < np.radians(3.0)


def test_open_door_frees_the_drawer(fresh):
    fresh.set_object_joint("door1", np.radians(90.0))
    pull(fresh, "drawer1", 40.0, 2.0)
    assert fresh.object_joint_state("drawer1")[0] > 0.2


def test_without_the_catch_the_drawer_pushes_the_door_open():
    domain = load_domain("kitchen")
    spec = domain.objects[0]
    cabinet = dataclasses.replace(spec.cabinet, door=dataclasses.replace(spec.cabinet.door, catch=None))
    no_catch = dataclasses.replace(domain, objects=(dataclasses.replace(spec, cabinet=cabinet),))
    with World.from_domain(no_catch, seed=1) as world:
        pull(world, "drawer1", 40.0, 2.0)
        assert world.object_joint_state("door1")[0] > np.radians(20.0)


def test_joint_friction_resists_small_forces(fresh):
    fresh.set_object_joint("door1", np.radians(95.0))
    friction = fresh.scene.object("cabinet1").articulation.joint("drawer1_slide").friction
    pull(fresh, "drawer1", 0.5 * friction, 1.0)
    assert fresh.object_joint_state("drawer1")[0] < 1e-3
    pull(fresh, "drawer1", 4.0 * friction, 1.0)
    assert fresh.object_joint_state("drawer1")[0] > 0.01


def test_door_catch_breaks_under_a_strong_pull(fresh):
    pull(fresh, "door1", 60.0, 1.0)
    assert fresh.object_joint_state("door1")[0] > np.radians(20.0)


def test_taxels_read_zero_in_free_space_and_rise_when_pressing():
    """A slide knob placed between the open fingers at home, then the gripper closes on it."""
    spec = SlideSpec("knob1", HandleSpec(shape="bar", thickness=0.02, length=0.06, standoff=0.03), travel=0.1)
    art = build_slide("track1", spec)
    X_OH = art.link_poses()["knob1_handle"]
    with World.from_domain("slide", seed=0) as world:
        X_WT = world.proprioception().X_WT
        placed = SceneObject("track1", art, pin.SE3(np.eye(3), X_WT.translation - X_OH.translation))
        world.reset(scene=Scene("taxels", 0, (placed,)))
        hold = holding(world.arm_state()[0])
        world.step_physics(24, hold)
        assert not world.tactile().taxels.any()
        world.command_gripper(None, force=20.0)
        world.step_physics(240, hold)
        reading = world.tactile()
        assert reading.taxels.shape == (2, 3)
        assert (reading.normal_force > 5.0).all()
        assert (reading.taxels >= 0).all() and reading.taxels.max(axis=1).min() > 0
        assert {"panda_leftfinger", "panda_rightfinger"} <= world.robot_links_touching("track1")


@pytest.mark.parametrize("part, door_deg", [("door1", 0.0), ("drawer1", 95.0)])
def test_handle_point_cloud_matches_the_link_geometry(fresh, part, door_deg):
    fresh.set_object_joint("door1", np.radians(door_deg))
    obj, pt = fresh.scene.part(part)
    cloud = fresh.point_cloud(obj.name, pt.handle_link)
    assert len(cloud) > 50
    error = obj.articulation.link(pt.handle_link).surface_distance(fresh.link_pose(obj.name, pt.handle_link), cloud)
    assert np.median(error) < 2e-3
    assert np.percentile(error, 95) < 5e-3


def test_reset_with_a_new_seed_resamples_the_scene():
    with World.from_domain("door", seed=0) as world:
        X0 = world.link_pose("cabinet1", "cabinet1")
        world.reset(seed=5)
        X5 = world.link_pose("cabinet1", "cabinet1")
        assert not np.allclose(X0.translation, X5.translation)
        assert np.allclose(X5.translation, load_domain("door").sample_scene(5).objects[0].X_WO.translation)


def test_observation_carries_every_sensor(fresh):
    obs = fresh.step()
    assert obs.proprio.q.shape == (7,) and obs.proprio.gripper_width == pytest.approx(0.08, abs=1e-3)
    assert set(obs.parts) == {"door1", "drawer1"}
    assert fresh.time == pytest.approx(1 / fresh.config.control_hz)


def test_world_benchmark_reports_its_figures():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "world.py"
    spec = importlib.util.spec_from_file_location("bench_world", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    figures = module.run(quick=True)
    for key in ("physics_steps_per_s", "control_steps_per_s", "scene_load_s", "camera_160x120_s"):
        assert figures[key] > 0
