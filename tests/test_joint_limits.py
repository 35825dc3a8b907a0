"""Joint limits of articulated parts hold in the physics, whatever the joint damping or the push.

Before: PyBullet's explicit URDF damping made a door with damping >= 50 flip its velocity every step (it
ended 4-25 deg past its closed stop), and its reactive limit let a pushed joint overshoot by a step of
travel, deeper overshoots never being corrected.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cip_tamp.learning import ArticulationExpert, CipEnv
from cip_tamp.robot.spec import load_robot_spec
from cip_tamp.scene import Scene, load_domain
from cip_tamp.world import World

PARTS = [("door", "door1"), ("drawer", "drawer1"), ("slide", "slide1"), ("lever", "lever1")]
TOLERANCE = 1e-3  # rad or m


def with_damping(scene: Scene, damping: float) -> Scene:
    objects = []
    for o in scene.objects:
        joints = tuple(dataclasses.replace(j, damping=damping) if j.type != "fixed" else j
                       for j in o.articulation.joints)
        objects.append(dataclasses.replace(o, articulation=dataclasses.replace(o.articulation, joints=joints)))
    return dataclasses.replace(scene, objects=tuple(objects))


def push_to_stop(world: World, part: str, newtons: float, towards_upper: bool, steps: int = 360) -> np.ndarray:
    """Push the handle along its path towards one end of travel, starting mid-travel; joint positions."""
    obj, pt = world.scene.part(part)
    joint, sim = obj.articulation.joint(pt.joint), world.object(obj.name)
    sim.set_joint(joint.name, 0.5 * (joint.lower + joint.upper))
    dq = 1e-4 if towards_upper else -1e-4
    qs = []
    for _ in range(steps):
        q = sim.joint_state(joint.name)[0]
        a, b = (obj.link_poses({joint.name: v})[pt.handle_link].translation for v in (q, q + dq))
        direction = (b - a) / np.linalg.norm(b - a)
        world.apply_force(obj.name, pt.handle_link, newtons * direction,
                          world.link_pose(obj.name, pt.handle_link).translation)
        world.step_physics()
        qs.append(sim.joint_state(joint.name)[0])
    return np.array(qs)


@pytest.mark.parametrize("damping", [0.0, 0.2, 5000.0])
@pytest.mark.parametrize(("domain", "part"), PARTS)
def test_a_hard_push_never_carries_a_joint_past_its_limits(domain, part, damping):
    dom = load_domain(domain)
    with World(with_damping(dom.sample_scene(0), damping), load_robot_spec("panda"), domain=dom) as world:
        obj, pt = world.scene.part(part)
        joint = obj.articulation.joint(pt.joint)
        for newtons in (30.0, 300.0):
            for towards_upper in (False, True):
                world.reset()
                q = push_to_stop(world, part, newtons, towards_upper)
                assert q.min() >= joint.lower - TOLERANCE, (newtons, towards_upper, q.min())
                assert q.max() <= joint.upper + TOLERANCE, (newtons, towards_upper, q.max())
                if damping < 1.0:  # a free joint reaches the stop it is pushed to and rests there
                    end = joint.upper if towards_upper else joint.lower
                    assert abs(q[-1] - end) < TOLERANCE, (newtons, towards_upper, q[-1])


def test_high_damping_slows_a_door_instead_of_shaking_it():
    dom = load_domain("door")
    with World(with_damping(dom.sample_scene(0), 5000.0), load_robot_spec("panda"), domain=dom) as world:
        door = world.object(world.scene.part("door1")[0].name)
        door.set_joint("door1_hinge", 0.3, -2.0)  # swinging shut
        speeds = []
        for _ in range(60):
            world.step_physics()
            speeds.append(abs(world.object_joint_state("door1")[1]))
        assert max(speeds) < 2.0  # the damping only ever brakes it
        assert world.object_joint_state("door1")[0] >= -TOLERANCE



@pytest.mark.parametrize("seed", [1, 2])
def test_a_joint_resting_on_its_stop_is_free_to_leave_it(seed):
    """A stop must not pin a joint resting a hair past its limit: the slide expert's pull stayed at 0.0 of
    travel in these scenes when every joint there was stopped, moving or not."""
    env = CipEnv("slide", "cip_bc")
    try:
        expert = ArticulationExpert(env)
        obs, _ = env.reset(seed=seed)
        expert.reset()
        for _ in range(env.task.horizon):
            obs, _, terminated, truncated, info = env.step(expert(obs))
            if terminated or truncated:
                break
        assert info["success"], (info["reason"], info["fraction"])
    finally:
        env.close()
