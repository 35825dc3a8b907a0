"""The planning scene against PyBullet: 1,000 random configurations in the kitchen, door at 4 angles."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from cip_tamp.motion import PlanningScene, disabled_pairs
from cip_tamp.motion.profile import CollisionConfig
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.world import World

DOOR_ANGLES = (0.0, 0.6, 1.2, 1.8)


def _bullet_distance(world: World, touching: frozenset[tuple[str, str]]) -> float:
    """Smallest signed distance between the robot and anything (objects, or its own non-touching links)."""
    c, body = world.client, world.robot.body
    d = [pt[8] for o in world.objects.values() for pt in p.getClosestPoints(body, o.body, 0.0, physicsClientId=c)]
    names = world.robot.index.links
    links = sorted({a for pr in touching for a in pr} | {n for n in names if n.startswith("panda_link") or "finger" in n
                                                          or n == "panda_hand"})
    for i, a in enumerate(links):
        for b in links[i + 1:]:
            if (a, b) in touching or (b, a) in touching:
                continue
            d += [pt[8] for pt in p.getClosestPoints(body, body, 0.0, names[a], names[b], physicsClientId=c)]
    return min(d, default=np.inf)


@pytest.fixture(scope="module")
def setup():
    spec = load_robot_spec("panda")
    robot = RobotModel(spec)
    world = World.from_domain("kitchen", seed=0)
    yield robot, world
    world.close()


def test_planning_scene_agrees_with_pybullet(setup):
    robot, world = setup
    pairs = disabled_pairs(robot)
    touching = pairs.adjacent | pairs.default  # links meant to touch; the sampled "never" pairs stay compared
    rng = np.random.default_rng(0)
    ours, theirs, fcl_same, n = [], [], [], 0
    for angle in DOOR_ANGLES:
        world.set_object_joint("door1", angle)
        coal = PlanningScene(robot, world.scene, CollisionConfig(padding=0.0),
                             {"cabinet1": {"door1_hinge": angle}})
        fcl = PlanningScene(robot, world.scene, CollisionConfig(backend="fcl", padding=0.0),
                            {"cabinet1": {"door1_hinge": angle}})
        for k in range(250):
            q = robot.random_configuration(rng)
            world.set_arm_positions(q)
            ours.append(coal.checker.in_collision(q))
            theirs.append(_bullet_distance(world, touching))
            if k < 50:
                fcl_same.append(fcl.checker.in_collision(q) == ours[-1])
            n += 1
    ours, theirs = np.array(ours), np.array(theirs)
    agree = np.mean(ours == (theirs < 0.0))
    missed_deep = int(np.sum(~ours & (theirs < -0.001)))
    summary = f"agree {agree:.4f}, collisions ours {ours.sum()} / PyBullet {(theirs < 0).sum()} of {n}"
    assert agree >= 0.995, summary
    assert missed_deep == 0, f"{missed_deep} configurations free for us but > 1 mm deep in PyBullet; {summary}"
    assert all(fcl_same), "coal and python-fcl disagree"
