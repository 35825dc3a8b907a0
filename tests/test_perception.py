"""Perception: merged clouds on the true surface, normals, local frames, the gripper model, candidates."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from cip_tamp.perception import (
    CandidateConfig,
    SceneObstacles,
    estimate_normals,
    gripper_model,
    local_frame,
    perceive_part,
    sample_candidates,
    voxel_downsample,
)
from cip_tamp.robot import load_robot_spec
from cip_tamp.scene import Articulation, Box, Link, Scene, SceneObject, Shape, pose
from cip_tamp.world import World


@pytest.fixture(scope="module")
def gripper():
    return gripper_model(load_robot_spec("panda"))


@pytest.fixture(scope="module")
def door():
    with World.from_domain("door", seed=0) as world:
        yield world


def test_voxel_merge_and_normals_face_the_camera():
    rng = np.random.default_rng(0)
    plane = np.column_stack([rng.uniform(-0.05, 0.05, (400, 2)), np.zeros(400)])
    merged, labels = voxel_downsample(np.concatenate([plane, plane + 1e-4]), 0.005, np.repeat([0, 1], 400))
    assert len(merged) < 400 and set(labels) <= {0, 1}
    normals = estimate_normals(plane, np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]), np.repeat([0, 1], 200), 10)
    assert np.allclose(normals[:200], [0, 0, 1], atol=1e-6) and np.allclose(normals[200:], [0, 0, -1], atol=1e-6)


def test_local_frame_of_a_bar_approaches_into_it_and_closes_across_it():
    rng = np.random.default_rng(1)
    angle, along = rng.uniform(-np.pi / 2, np.pi / 2, 600), rng.uniform(-0.04, 0.04, 600)
    bar = np.column_stack([along, 0.01 * np.sin(angle), -0.01 * np.cos(angle)])  # front half of a bar on x
    normals = np.column_stack([np.zeros(600), np.sin(angle), -np.cos(angle)])  # outward, towards -z
    R = local_frame(bar, normals)
    assert abs(R[:, 0] @ [1, 0, 0]) > 0.99  # x along the bar
    assert R[:, 2] @ [0, 0, 1] > 0.99  # approach into the surface
    assert np.allclose(R.T @ R, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)


def test_gripper_model_matches_the_hand_in_pybullet(gripper, door):
    """Pads measured from the finger hulls: their inner faces sit at the open fingers' half width."""
    assert gripper.closing_max[1] == pytest.approx(gripper.max_width / 2, abs=1e-3)
    assert np.all(gripper.closing_min < 0) and np.all(gripper.closing_max > 0)
    # PyBullet's finger links, at home with the fingers open, lie inside the model's hulls
    robot = door.robot
    X_WT = robot.tcp_pose()
    for link in robot.pads:
        aabb_lo, aabb_hi = p.getAABB(robot.body, link, physicsClientId=door.client)
        centre_G = X_WT.actInv(np.add(aabb_lo, aabb_hi) / 2)
        piece = min(gripper.pieces, key=lambda pc: np.linalg.norm(pc.centre - centre_G))
        assert np.linalg.norm(piece.centre - centre_G) < 0.01
    assert gripper.in_closing_region(np.zeros((1, 3)))[0]


def test_scene_obstacles_catch_a_hand_inside_a_box(gripper):
    box = Link("block", (Shape(Box((0.1, 0.1, 0.1)), pose()),), 1.0)
    scene = Scene("test", 0, (SceneObject("block", Articulation("block", (box,), ()), pin.SE3.Identity()),))
    obstacles = SceneObstacles(scene)
    assert obstacles.collides(gripper, pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.05])))
    assert not obstacles.collides(gripper, pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.2])))
    assert SceneObstacles(scene, padding=0.02).collides(gripper, pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.0575])))


def test_merged_cloud_lies_on_the_handle_and_candidates_are_clear_of_it(door, gripper):
    obj = door.scene.object("cabinet1")
    handle = obj.articulation.link("door1_handle")
    cameras = door.views_of("cabinet1", "door1_handle", width=320, height=240)
    assert len(cameras) >= 2
    cloud = perceive_part(door, "cabinet1", "door1_handle", cameras)
    X_WH = door.link_pose("cabinet1", "door1_handle")
    assert np.max(handle.surface_distance(X_WH, cloud.points)) < 0.002
    assert np.allclose(np.linalg.norm(cloud.normals, axis=1), 1.0)
    single = perceive_part(door, "cabinet1", "door1_handle", cameras[:1])
    assert len(cloud.points) > 1.3 * len(single.points)  # the second view adds surface the first missed
    found = sample_candidates(cloud, gripper, CandidateConfig(samples=20))
    assert found.sampled == sum(found.rejected.values()) + len(found.candidates)
    for c in found.candidates:
        p_G = (cloud.points - c.X_WG.translation) @ c.X_WG.rotation
        assert gripper.in_closing_region(p_G).sum() >= CandidateConfig().min_points
        assert 0 < c.width < gripper.max_width


def test_views_see_the_kitchen_drawer_handle_past_the_arm_and_the_open_door():
    """The two views are clear of the arm at home and the open door, one each side of the handle, so
    the merged cloud shows both sides of the bar and its grasps survive the antipodal test."""
    from cip_tamp.cip.grasp_search import find_grasps
    from cip_tamp.control import ControlLoop
    from cip_tamp.motion import PlanningScene, load_profile

    with World.from_domain("kitchen", seed=8) as world:
        _, door = world.scene.part("door1")
        world.set_object_joint("door1", door.closed + 0.85 * (door.open - door.closed))
        body = world.object("cabinet1")
        handle = body.index.link("drawer1_handle")
        cams = world.views_of("cabinet1", "drawer1_handle")
        for cam in cams:
            hit = p.rayTest(cam.eye, cam.target, physicsClientId=world.client)[0]
            assert (hit[0], hit[1]) == (body.body, handle), cam.eye
        offsets = [np.asarray(c.eye) - np.asarray(c.target) for c in cams]
        R_WO = world.scene.object("cabinet1").X_WO.rotation
        assert (R_WO.T @ offsets[0])[1] < 0 < (R_WO.T @ offsets[1])[1]  # one right, one left of the handle
        scene = PlanningScene(ControlLoop(world).model, world.scene, load_profile().collision,
                              {n: o.joint_positions() for n, o in world.objects.items()})
        assert len(find_grasps(world, scene, "drawer1").reachable) >= 3
