"""Collision checking with coal through pinocchio: convex hulls, a broad phase, batched in C++.

Why this backend by default: on the kitchen it checks a configuration several times faster than
python-fcl (see docs/motion.md for the measured figures), and a whole edge of a motion is checked in
one C++ call (``computeCollisionsInParallel`` on a one-thread pool), so Python is out of the loop.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import coal
import numpy as np
import pinocchio as pin

from cip_tamp.motion.collision import Obstacle, robot_pairs
from cip_tamp.motion.robot_geometry import RobotHull
from cip_tamp.robot import RobotModel
from cip_tamp.scene import Box


def coal_convex(vertices: np.ndarray) -> coal.ConvexBase:
    points = coal.StdVec_Vec3s()
    for v in np.asarray(vertices, dtype=float):
        points.append(v)
    return coal.Convex.convexHull(points, False, "")


def coal_primitive(obstacle: Obstacle) -> coal.CollisionGeometry:
    g = obstacle.geometry
    return coal.Box(*g.size) if isinstance(g, Box) else coal.Cylinder(g.radius, g.length)


def robot_geometry_model(hulls: Sequence[RobotHull]) -> pin.GeometryModel:
    """A pinocchio geometry model holding the hulls (no collision pairs yet)."""
    gmodel = pin.GeometryModel()
    for h in hulls:
        gmodel.addGeometryObject(pin.GeometryObject(h.name, h.joint, h.frame, h.X_JG, coal_convex(h.vertices)))
    return gmodel


class CoalChecker:
    """The default :class:`~cip_tamp.motion.collision.CollisionChecker`."""

    def __init__(self, robot: RobotModel, hulls: Sequence[RobotHull], disabled: frozenset[tuple[str, str]],
                 obstacles: Sequence[Obstacle]) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = self.model.createData()
        self.gmodel = robot_geometry_model(hulls)
        self._obstacle_ids = {}
        for ob in obstacles:
            self._obstacle_ids[ob.name] = self.gmodel.addGeometryObject(
                pin.GeometryObject(ob.name, 0, 0, ob.X_WS, coal_primitive(ob)))
        for i, j in robot_pairs(hulls, disabled):
            self.gmodel.addCollisionPair(pin.CollisionPair(i, j))
        for i in range(len(hulls)):
            for j in self._obstacle_ids.values():
                self.gmodel.addCollisionPair(pin.CollisionPair(i, j))
        self.gdata = self.gmodel.createData()
        self._pool = pin.BroadPhaseManagerPool_DynamicAABBTreeCollisionManager(self.model, self.gmodel, 1)
        self._single_data = self.gmodel.createData()  # a broad phase of its own: one call per state, no copies
        self._single = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(self.model, self.gmodel, self._single_data)
        self._q_base = robot.full_q(np.asarray(robot.spec.home))
        self.checks = 0
        self._names = [go.name for go in self.gmodel.geometryObjects]  # fixed once built
        self._pair_names = [(self._names[cp.first], self._names[cp.second]) for cp in self.gmodel.collisionPairs]

    def _full(self, Q: np.ndarray) -> np.ndarray:
        """Arm rows (n, dof) → pinocchio columns (nq, n), the layout the pool expects."""
        full = np.repeat(self._q_base[:, None], len(Q), axis=1)
        full[self.robot.arm_q_index, :] = np.asarray(Q, dtype=float).T
        return full

    def in_collision(self, q: np.ndarray) -> bool:
        full = self._q_base.copy()
        full[self.robot.arm_q_index] = q
        self.checks += 1
        return bool(pin.computeCollisions(self.model, self.data, self._single, full, True))

    def any_in_collision(self, Q: np.ndarray) -> bool:
        res = pin.computeCollisionsInParallel(1, self._pool, self._full(Q), True, True)
        hit = np.flatnonzero(res)
        self.checks += int(hit[0]) + 1 if len(hit) else len(Q)
        return bool(len(hit))

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        pin.computeCollisions(self.model, self.data, self.gmodel, self.gdata, self._full(q[None, :])[:, 0], False)
        return [names for names, res in zip(self._pair_names, self.gdata.collisionResults) if res.isCollision()]

    def set_obstacle_poses(self, poses: Mapping[str, pin.SE3]) -> None:
        ids = [self._obstacle_ids[name] for name in poses]
        for name, X_WS in poses.items():
            self.gmodel.geometryObjects[self._obstacle_ids[name]].placement = X_WS
        self._pool.sync(self.gmodel, ids)
