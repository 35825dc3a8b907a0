"""Self-collision pairs to ignore, found by sampling the robot -- what an SRDF generator computes.

Why computed: a hand-written list per robot is either incomplete (false self-collisions make the
planner fail) or too generous (real self-collisions slip through). Like MoveIt's setup assistant, a
link pair is disabled when it is *adjacent* (rigidly attached or joined by one joint), collides in
the *default* configuration (home, gripper closed: its rest state), collides in nearly *always*
every sample (overlapping meshes), or -- optionally, for speed -- *never* collides in any sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cip_tamp.motion.coal_checker import robot_geometry_model
from cip_tamp.motion.robot_geometry import RobotHull, robot_hulls
from cip_tamp.robot import RobotModel
from cip_tamp.schema import require

LinkPair = tuple[str, str]


@dataclass(frozen=True)
class SelfCollisionConfig:
    """How the disabled pairs are sampled; ``disable_never`` trades certainty for fewer checks."""

    samples: int = 10000
    always_fraction: float = 0.95
    disable_never: bool = True
    seed: int = 0

    def __post_init__(self) -> None:
        require(self.samples >= 100, "samples", "expected at least 100 samples")
        require(0.5 < self.always_fraction <= 1.0, "always_fraction", "expected a fraction in (0.5, 1]")


@dataclass(frozen=True)
class DisabledPairs:
    """Disabled link pairs by reason (each pair sorted by name, listed under its first reason)."""

    adjacent: frozenset[LinkPair]
    default: frozenset[LinkPair]
    always: frozenset[LinkPair]
    never: frozenset[LinkPair]
    samples: int

    @property
    def all(self) -> frozenset[LinkPair]:
        return self.adjacent | self.default | self.always | self.never


def _pair(a: str, b: str) -> LinkPair:
    return (a, b) if a < b else (b, a)


def _adjacent(robot: RobotModel, hulls: tuple[RobotHull, ...]) -> set[LinkPair]:
    """Each link with geometry and its nearest ancestor link with geometry (links without any collapse)."""
    frames = robot.model.frames
    with_geometry = {h.frame: h.link for h in hulls}
    pairs = set()
    for h in hulls:
        f = frames[h.frame].parentFrame
        while f != 0 and f not in with_geometry:
            f = frames[f].parentFrame
        if f in with_geometry and with_geometry[f] != h.link:
            pairs.add(_pair(h.link, with_geometry[f]))
    return pairs


def _sample_q(robot: RobotModel, rng: np.random.Generator, n: int) -> np.ndarray:
    """Full pinocchio configurations: arm within the spec's limits, fingers anywhere in their range."""
    lo, hi = robot.model.lowerPositionLimit.copy(), robot.model.upperPositionLimit.copy()
    lo[robot.arm_q_index], hi[robot.arm_q_index] = robot.lower, robot.upper
    return rng.uniform(lo, hi, size=(n, robot.model.nq))


def _compute(robot: RobotModel, config: SelfCollisionConfig) -> DisabledPairs:
    hulls = robot_hulls(robot)
    adjacent = _adjacent(robot, hulls)
    gmodel = robot_geometry_model(hulls)
    pair_links = []
    for i, a in enumerate(hulls):
        for j in range(i + 1, len(hulls)):
            key = _pair(a.link, hulls[j].link)
            if a.link != hulls[j].link and key not in adjacent:
                gmodel.addCollisionPair(pin.CollisionPair(i, j))
                pair_links.append(key)
    gdata, data = gmodel.createData(), robot.model.createData()

    def colliding(q: np.ndarray) -> np.ndarray:
        pin.computeCollisions(robot.model, data, gmodel, gdata, q, False)
        return np.array([r.isCollision() for r in gdata.collisionResults])

    reference = robot.full_q(np.asarray(robot.spec.home))
    reference[robot.finger_q_index] = robot.model.lowerPositionLimit[robot.finger_q_index]
    at_default = colliding(reference)
    counts = np.zeros(len(pair_links))
    for q in _sample_q(robot, np.random.default_rng(config.seed), config.samples):
        counts += colliding(q)
    default = {k for k, hit in zip(pair_links, at_default) if hit}
    always = {k for k, c in zip(pair_links, counts) if c >= config.always_fraction * config.samples} - default
    never = {k for k, c in zip(pair_links, counts) if c == 0} - default if config.disable_never else set()
    return DisabledPairs(frozenset(adjacent), frozenset(default), frozenset(always), frozenset(never), config.samples)


def disabled_pairs(robot: RobotModel, config: SelfCollisionConfig = SelfCollisionConfig()) -> DisabledPairs:
    """The robot's disabled link pairs (cached per URDF and config: sampling takes a fraction of a second)."""
    key = (str(robot.spec.urdf_path), config)
    if key not in _CACHE:
        _CACHE[key] = _compute(robot, config)
    return _CACHE[key]


_CACHE: dict[tuple[str, SelfCollisionConfig], DisabledPairs] = {}
