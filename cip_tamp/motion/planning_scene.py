"""The planner's own model of the world: robot hulls plus the scene's links at their joint positions.

Why its own model: planning never asks the simulator (the same code could drive a real robot). It is
built from the same :class:`~cip_tamp.scene.Scene` the world loads, and kept current by
:meth:`PlanningScene.sync` with the object joint positions the world (or a real robot) reports.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from cip_tamp.errors import UnknownNameError
from cip_tamp.motion.coal_checker import CoalChecker
from cip_tamp.motion.collision import CollisionChecker, Obstacle
from cip_tamp.motion.fcl_checker import FclChecker
from cip_tamp.motion.profile import CollisionConfig
from cip_tamp.motion.resolution import lever_arms, motion_steps
from cip_tamp.motion.robot_geometry import RobotHull, robot_hulls
from cip_tamp.motion.self_collision import DisabledPairs, disabled_pairs
from cip_tamp.robot import RobotModel
from cip_tamp.scene import Box, Scene, Shape

JointPositions = Mapping[str, Mapping[str, float]]  # object name → joint name → position
_BACKENDS = {"coal": CoalChecker, "fcl": FclChecker}
_GEOMETRY: dict[tuple[str, float], tuple[tuple[RobotHull, ...], np.ndarray]] = {}


def _robot_geometry(robot: RobotModel, margin: float) -> tuple[tuple[RobotHull, ...], np.ndarray]:
    """Hulls and lever arms, computed once per URDF and margin (both take a fraction of a second)."""
    key = (str(robot.spec.urdf_path), margin)
    if key not in _GEOMETRY:
        hulls = robot_hulls(robot, margin)
        _GEOMETRY[key] = hulls, lever_arms(robot, hulls)
    return _GEOMETRY[key]


def _inflate(shape: Shape, padding: float) -> Box | object:
    g = shape.geometry
    if isinstance(g, Box):
        return Box(tuple(s + 2 * padding for s in g.size))
    return type(g)(g.radius + padding, g.length + 2 * padding)


class PlanningScene:
    """Robot + obstacles + a collision checker; ``joint_positions`` mirrors the objects' joints."""

    def __init__(self, robot: RobotModel, scene: Scene, config: CollisionConfig | None = None,
                 joint_positions: JointPositions | None = None) -> None:
        self.robot, self.scene = robot, scene
        self.config = config = config or CollisionConfig()
        self.joint_positions: dict[str, dict[str, float]] = {
            o.name: {j.name: 0.0 for j in o.articulation.movable_joints} for o in scene.objects}
        self._check_names(joint_positions or {})
        for name, q in (joint_positions or {}).items():
            self.joint_positions[name].update(q)
        self.disabled: DisabledPairs = disabled_pairs(robot, config.self_collision)
        self.obstacles = self._obstacles()
        hulls, self.lever_arms = _robot_geometry(robot, config.robot_margin)
        self.checker: CollisionChecker = _BACKENDS[config.backend](robot, hulls, self.disabled.all, self.obstacles)

    def _check_names(self, positions: JointPositions) -> None:
        for name, q in positions.items():
            if name not in self.joint_positions:
                raise UnknownNameError("object", name, list(self.joint_positions))
            for joint in q:
                if joint not in self.joint_positions[name]:
                    raise UnknownNameError(f"joint of object '{name}'", joint, list(self.joint_positions[name]))

    def _obstacles(self) -> list[Obstacle]:
        obstacles = []
        for obj in self.scene.objects:
            poses = obj.link_poses(self.joint_positions[obj.name])
            for link in obj.articulation.links:
                for k, shape in enumerate(link.shapes):
                    obstacles.append(Obstacle(f"{obj.name}/{link.name}/{k}", f"{obj.name}/{link.name}",
                                              _inflate(shape, self.config.padding), poses[link.name] * shape.X_LS))
        return obstacles

    def sync(self, joint_positions: JointPositions) -> None:
        """Move the objects' links to the reported joint positions (missing joints keep theirs)."""
        self._check_names(joint_positions)
        for name, q in joint_positions.items():
            self.joint_positions[name].update({j: float(v) for j, v in q.items()})
        moved = self._obstacles()
        changed = {new.name: new.X_WS for old, new in zip(self.obstacles, moved) if not old.X_WS.isApprox(new.X_WS, 1e-12)}
        self.obstacles = moved
        if changed:
            self.checker.set_obstacle_poses(changed)

    def owner(self, geometry: str) -> str | None:
        """The ``object/link`` a collision geometry belongs to, or None for a robot geometry."""
        return geometry.rsplit("/", 1)[0] if "/" in geometry else None

    def is_free(self, q: np.ndarray) -> bool:
        return not self.checker.in_collision(q)

    def nearest_free(self, q: np.ndarray, seed: int, radii: tuple[float, ...] = (0.02, 0.05, 0.1, 0.2, 0.35),
                     samples: int = 64, moved_along: bool = True) -> np.ndarray | None:
        """A free configuration near ``q`` (within the joint limits), sampled ever wider and the nearest
        (max-norm) of the first radius that has one whose straight joint line from ``q`` touches nothing
        ``q`` does not already touch (:meth:`leaves_cleanly`); None if none within the last radius. A
        start-state 'jiggle': the least motion that gives a planner a start from a configuration in contact.
        Why the line checked: the arm moves along it, and a jiggle of 0.2 rad swept a hand resting on the
        door it opened into a neighbouring cabinet's open door (kitchen_three). ``moved_along=False`` for a
        goal the arm is planned to rather than moved straight to (home's parking place): no line then."""
        rng = np.random.default_rng(seed)
        touching = frozenset(self.checker.colliding_pairs(q))
        for radius in radii:
            nearby = np.clip(q + rng.uniform(-radius, radius, (samples, len(q))), self.robot.lower, self.robot.upper)
            nearest = next((c for c in nearby[np.argsort(np.max(np.abs(nearby - q), axis=1))]
                            if self.is_free(c) and (not moved_along or self.leaves_cleanly(q, c, touching))), None)
            if nearest is not None:
                return nearest
        return None

    def leaves_cleanly(self, q0: np.ndarray, q1: np.ndarray, touching: frozenset[tuple[str, str]]) -> bool:
        """Whether every configuration on the straight joint line ``q0`` → ``q1`` collides in no pair but
        ``touching`` (those of ``q0``: contacts the motion leaves, not new ones)."""
        steps = motion_steps(q0, q1, self.lever_arms, self.config.max_motion_between_checks)
        states = q0 + (np.arange(1, steps + 1) / steps)[:, None] * (np.asarray(q1) - q0)
        if not self.checker.any_in_collision(states):
            return True
        return all(set(self.checker.colliding_pairs(state)) <= touching for state in states)

    def colliding_pairs(self, q: np.ndarray, allowed: frozenset[str] = frozenset()) -> list[tuple[str, str]]:
        """Colliding pairs at ``q`` except robot contacts with the ``allowed`` scene links (``object/link``)."""
        return [(a, b) for a, b in self.checker.colliding_pairs(q)
                if self.owner(a) not in allowed and self.owner(b) not in allowed]

    def link_pose(self, obj: str, link: str) -> pin.SE3:
        """World pose of one scene link at the current joint positions."""
        return self.scene.object(obj).link_poses(self.joint_positions[obj])[link]
