"""Collision checking with python-fcl: the same hulls and obstacles, checked from Python.

Why kept beside coal: python-fcl is the project's stated collision library and a second, independent
implementation is what the agreement tests and the benchmark compare the default against. It is
slower here because every link transform and every self pair crosses into Python per configuration.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import fcl
import numpy as np
import pinocchio as pin

from cip_tamp.motion.collision import Obstacle, robot_pairs
from cip_tamp.motion.robot_geometry import RobotHull
from cip_tamp.robot import RobotModel
from cip_tamp.scene import Box


def _transform(X: pin.SE3) -> fcl.Transform:
    return fcl.Transform(X.rotation, X.translation)


def _convex(h: RobotHull) -> fcl.Convex:
    faces = np.hstack([np.full((len(h.faces), 1), 3), h.faces]).ravel()
    return fcl.Convex(np.asarray(h.vertices, dtype=float), len(h.faces), faces)


def _primitive(ob: Obstacle):
    g = ob.geometry
    return fcl.Box(*g.size) if isinstance(g, Box) else fcl.Cylinder(g.radius, g.length)


class FclChecker:
    """A :class:`~cip_tamp.motion.collision.CollisionChecker` on python-fcl (DynamicAABBTree broad phase)."""

    def __init__(self, robot: RobotModel, hulls: Sequence[RobotHull], disabled: frozenset[tuple[str, str]],
                 obstacles: Sequence[Obstacle]) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        self._hulls = tuple(hulls)
        self._robot_objs = [fcl.CollisionObject(_convex(h), fcl.Transform()) for h in hulls]
        self._pairs = robot_pairs(hulls, disabled)
        self._obstacles = {ob.name: fcl.CollisionObject(_primitive(ob), _transform(ob.X_WS)) for ob in obstacles}
        self._robot_mgr = fcl.DynamicAABBTreeCollisionManager()
        self._robot_mgr.registerObjects(self._robot_objs)
        self._robot_mgr.setup()
        self._env_mgr = fcl.DynamicAABBTreeCollisionManager()
        self._env_mgr.registerObjects(list(self._obstacles.values()))
        self._env_mgr.setup()
        self.checks = 0

    def _place(self, q: np.ndarray) -> None:
        pin.forwardKinematics(self.robot.model, self.data, self.robot.full_q(q))
        for obj, h in zip(self._robot_objs, self._hulls):
            obj.setTransform(_transform(self.data.oMi[h.joint] * h.X_JG))
        self._robot_mgr.update()

    def in_collision(self, q: np.ndarray) -> bool:
        self.checks += 1
        self._place(q)
        if self._obstacles:
            cd = fcl.CollisionData()
            self._robot_mgr.collide(self._env_mgr, cd, fcl.defaultCollisionCallback)
            if cd.result.is_collision:
                return True
        return any(fcl.collide(self._robot_objs[i], self._robot_objs[j]) for i, j in self._pairs)

    def any_in_collision(self, Q: np.ndarray) -> bool:
        return any(self.in_collision(q) for q in Q)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        self._place(q)
        names = [h.name for h in self._hulls]
        hits = [(names[i], names[j]) for i, j in self._pairs if fcl.collide(self._robot_objs[i], self._robot_objs[j])]
        for name, ob in self._obstacles.items():
            hits += [(names[i], name) for i, r in enumerate(self._robot_objs) if fcl.collide(r, ob)]
        return hits

    def set_obstacle_poses(self, poses: Mapping[str, pin.SE3]) -> None:
        for name, X_WS in poses.items():
            self._obstacles[name].setTransform(_transform(X_WS))
        self._env_mgr.update()
