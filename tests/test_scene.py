"""Domains load, sample deterministically, and reject malformed YAML with one clear line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from cip_tamp.errors import ConfigError, UnknownNameError
from cip_tamp.scene import available_domains, load_domain, to_urdf
from cip_tamp.scene.articulation import Box, Cylinder

DOMAINS = ["door", "drawer", "kitchen", "lever", "slide"]


def test_every_domain_is_listed():
    assert set(DOMAINS) <= set(available_domains())


@pytest.mark.parametrize("name", DOMAINS)
def test_domain_loads_and_samples_deterministically(name):
    domain = load_domain(name)
    a, b, c = domain.sample_scene(3), domain.sample_scene(3), domain.sample_scene(4)
    assert to_urdf(a.objects[0].articulation) == to_urdf(b.objects[0].articulation)
    assert a.objects[0].X_WO == b.objects[0].X_WO
    assert a.objects[0].X_WO != c.objects[0].X_WO
    for obj in a.objects:
        for part in obj.articulation.parts:
            assert obj.articulation.joint(part.joint).child == part.link
            assert part.handle_link in obj.articulation.subtree(part.link)
            assert part.opening(part.open) == pytest.approx(1.0)


def test_kitchen_ranges_are_at_least_the_issue_minimum():
    poses = [load_domain("kitchen").sample_scene(s).object("cabinet1").X_WO for s in range(60)]
    xy = np.array([X.translation[:2] for X in poses])
    yaw = np.array([math.atan2(X.rotation[1, 0], X.rotation[0, 0]) for X in poses])
    assert np.ptp(xy[:, 0]) > 0.09 and np.ptp(xy[:, 1]) > 0.09
    assert np.ptp(np.degrees(yaw)) > 19


def test_kitchen_names_its_parts_and_declares_door_drawer_collisions():
    scene = load_domain("kitchen").sample_scene(0)
    assert set(scene.parts) == {"door1", "drawer1"}
    obj, door = scene.part("door1")
    assert door.catch is not None and door.open > door.closed
    assert ("door1", "drawer1_handle") in obj.articulation.collide_pairs
    with pytest.raises(UnknownNameError, match="Did you mean 'drawer1'"):
        scene.part("drawer2")


def test_unknown_domain_lists_the_known_ones():
    with pytest.raises(UnknownNameError, match="kitchen"):
        load_domain("kitchn")


def test_link_poses_follow_the_joints():
    obj, drawer = load_domain("kitchen").sample_scene(0).part("drawer1")
    closed, pulled = obj.link_poses(), obj.link_poses({drawer.joint: 0.1})
    moved = closed[drawer.handle_link].actInv(pulled[drawer.handle_link]).translation
    # the drawer slides out along the object's -x (towards the robot)
    assert np.allclose(obj.X_WO.rotation @ moved, obj.X_WO.rotation @ np.array([-0.1, 0, 0]), atol=1e-12)
    with pytest.raises(UnknownNameError):
        obj.link_poses({"no_such_joint": 0.0})


def test_shape_distance_is_zero_on_the_surface():
    box, cyl = Box((0.2, 0.1, 0.4)), Cylinder(0.01, 0.1)
    assert box.surface_distance(np.array([[0.1, 0.0, 0.0], [0.0, 0.0, 0.0]])) == pytest.approx([0.0, 0.05])
    assert cyl.surface_distance(np.array([[0.01, 0.0, 0.0], [0.0, 0.0, 0.06]])) == pytest.approx([0.0, 0.01])


def _broken(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load((Path(load_domain("kitchen").source)).read_text())
    edit(data)
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "edit, field, expected",
    [
        (lambda d: d["objects"][0]["cabinet"].update(colour="red"), "objects[0].cabinet.colour", "unknown key"),
        (lambda d: d["objects"][0].pop("pose"), "objects[0].pose", "missing"),
        (lambda d: d["objects"][0]["cabinet"]["door"].update(width=-0.3), "objects[0].cabinet.door.width", "> 0"),
        (lambda d: d["objects"][0]["cabinet"]["door"].update(range_deg=[105, 0]),
         "objects[0].cabinet.door.range_deg", "inverted"),
        (lambda d: d["objects"][0]["pose"].update(x=[0.8, 0.6]), "objects[0].pose.x", "inverted"),
        (lambda d: d["objects"][0]["cabinet"]["drawer"].update(width=0.5), "objects[0].cabinet.drawer.width",
         "inside width"),
    ],
)
def test_malformed_domain_fails_with_one_line_naming_file_and_field(tmp_path, edit, field, expected):
    path = _broken(tmp_path, edit)
    with pytest.raises(ConfigError) as err:
        load_domain(path)
    message = str(err.value)
    assert "\n" not in message and str(path) in message and f"'{field}'" in message and expected in message


def _grasp_frames(X_WH):
    """Grasps of a handle: approach towards its surface (handle x) turned by up to 0.5 rad about the grip
    axis, fingers across the grip axis, both rolls. A straight-on approach alone is not enough: it needs
    panda_joint6 ~ q2 - q4 + pi/2, past its 3.75 rad limit for targets this near."""
    import pinocchio as pin

    R_HT = np.column_stack([[0, 0, -1], [0, 1, 0], [1, 0, 0]])
    return [X_WH * pin.SE3(pin.utils.rpyToMatrix(0, 0, turn) @ R_HT @ pin.utils.rpyToMatrix(0, 0, roll),
                           np.zeros(3)) for turn in (0.0, 0.5, -0.5) for roll in (0.0, np.pi)]


@pytest.mark.slow
@pytest.mark.parametrize("name", DOMAINS)
def test_handles_are_reachable_by_the_panda(name):
    """A sanity check of the chosen placements: every handle, closed and 80 % open, has an IK solution."""
    from cip_tamp.robot.ik import IKConfig, NoIKSolution, solve_ik
    from cip_tamp.robot.model import RobotModel
    from cip_tamp.robot.spec import load_robot_spec

    model = RobotModel(load_robot_spec("panda"))
    config = IKConfig(restarts=24, solutions=1, max_iterations=1000)
    domain = load_domain(name)
    for seed in range(3):
        for obj in domain.sample_scene(seed).objects:
            for part in obj.articulation.parts:
                for fraction in (0.0, 0.8):
                    q = {part.joint: part.closed + fraction * (part.open - part.closed)}
                    X_WH = obj.link_poses(q)[part.handle_link]
                    reached = False
                    for X_WT in _grasp_frames(X_WH):
                        try:
                            solve_ik(model, X_WT, config=config)
                            reached = True
                            break
                        except NoIKSolution:
                            continue
                    assert reached, f"{name} seed {seed}: {part.name} at {fraction:.0%} open is out of reach"
