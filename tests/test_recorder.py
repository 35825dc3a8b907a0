"""Recording: frames follow simulated time through any stepping, and the GIF lands whole."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np
import pybullet as p
import pytest

from cip_tamp.world import World
from cip_tamp.world.filming import CAPTION_RGB, FLOOR_RGB
from cip_tamp.world.recorder import Recorder
from cip_tamp.world.stand_in import StandIn


def test_recorder_samples_sim_time_and_writes_gif(tmp_path):
    with World.from_domain("kitchen", seed=0) as world:
        recorder = Recorder(world, fps=10)
        with recorder:
            for _ in range(48):  # 0.2 s at 240 Hz, one physics step per call as the controllers do
                world.step_physics(1)
        world.step_physics(24)  # detached: no more frames
        assert recorder.count == 3  # at t = 0, 0.1 and 0.2 s
        out = recorder.save(tmp_path / "run.gif")
    frames = iio.imread(out, index=None)
    assert frames.shape[0] == 3 and frames.shape[-1] in (3, 4)
    assert [p.name for p in tmp_path.iterdir()] == ["run.gif"]


def test_frames_carry_a_caption_and_a_floor_and_follow_the_worked_part(tmp_path):
    """Before: frames had no caption, no floor (the renderer's background under the robot) and came
    from a fixed camera on the robot's right, behind the opened kitchen door."""
    with World.from_domain("kitchen", seed=0) as world:
        world.set_object_joint("door1", np.radians(95.0))
        world.activity.step, world.activity.phase, world.activity.part = "open_drawer drawer1", "policy", "drawer1"
        recorder = Recorder(world, fps=10)
        with recorder:
            for _ in range(24):
                world.step_physics(1)
        cam = recorder._camera()
        seen = world.render(cam)
        obj, pt = world.scene.part("drawer1")
        sim = world.object(obj.name)
        out = recorder.save(tmp_path / "run.gif")
    frames = iio.imread(out, index=None)[..., :3]
    assert frames.shape[0] == 2 and frames.shape[1] > seen.rgb.shape[0]  # a caption strip below the picture
    picture, strip = frames[:, :seen.rgb.shape[0]], frames[:, seen.rgb.shape[0]:]
    assert (np.abs(strip.astype(int) - CAPTION_RGB).sum(-1) < 30).mean() > 0.7  # the strip's colour...
    assert (strip.min(-1) > 180).any(axis=(1, 2)).all()  # ...with light text in every frame
    assert not np.array_equal(strip[0], strip[1])  # the simulated time differs
    floor = np.zeros(picture.shape[1:3], bool)
    for colour in FLOOR_RGB:
        floor |= np.abs(picture[-1].astype(int) - colour).sum(-1) < 12
    assert floor[-20:].mean() > 0.3  # the lower image looks down at the floor...
    assert floor[seen.body < 0].mean() > 0.5 and floor[seen.body >= 0].mean() < 0.05
    # ...and the camera looks at the drawer's handle past the open door
    centre = seen.body[cam.height // 2, cam.width // 2], seen.link[cam.height // 2, cam.width // 2]
    assert centre == (sim.body, sim.index.link(pt.handle_link))


@pytest.mark.parametrize("robot", ["panda", "iiwa"])
def test_the_stand_in_is_posed_like_the_world_with_its_robot_drawn_by_collision_meshes(robot):
    with World.from_domain("kitchen", seed=2, robot=robot) as world:
        q = np.array(world.robot.spec.home) + 0.2
        world.set_arm_positions(q)
        world.set_object_joint("door1", 1.0)
        stand_in = StandIn(world)
        try:
            copy = stand_in.pose_like(world)
            assert np.allclose(copy.robot.tcp_pose().homogeneous, world.robot.tcp_pose().homogeneous, atol=1e-6)
            assert copy.object_joint_state("door1")[0] == pytest.approx(1.0)
            body, client = copy.robot.body, copy.client
            visual = {s[4] for s in p.getVisualShapeData(body, physicsClientId=client) if s[2] == p.GEOM_MESH}
            collision = {s[4] for link in range(-1, p.getNumJoints(body, physicsClientId=client))
                         for s in p.getCollisionShapeData(body, link, physicsClientId=client) if s[2] == p.GEOM_MESH}
            assert visual and visual <= collision
        finally:
            stand_in.close()
