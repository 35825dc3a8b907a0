"""The scene's primitives as fcl objects, to keep a free-floating gripper out of them.

Why before IK: a candidate whose hand sits inside the door panel behind the handle (where the
handle hides the panel from the cameras) is cheap to reject here and costly to reject after a
dozen IK restarts. The full arm is checked later against the motion layer's planning scene.
"""

from __future__ import annotations

from collections.abc import Mapping

import fcl
import pinocchio as pin

from cip_tamp.perception.gripper import GripperModel
from cip_tamp.scene import Box, Scene


def _transform(X: pin.SE3) -> fcl.Transform:
    return fcl.Transform(X.rotation, X.translation)


class SceneObstacles:
    """Every shape of every scene object at the given joint positions (object → joint → value), grown
    by ``padding`` on every side (use the planning scene's, so a hand that passes here fits there too)."""

    def __init__(self, scene: Scene, joint_positions: Mapping[str, Mapping[str, float]] | None = None,
                 padding: float = 0.0) -> None:
        objects = []
        for obj in scene.objects:
            poses = obj.link_poses(dict((joint_positions or {}).get(obj.name, {})))
            for link in obj.articulation.links:
                for shape in link.shapes:
                    g = shape.geometry
                    geom = (fcl.Box(*(s + 2 * padding for s in g.size)) if isinstance(g, Box)
                            else fcl.Cylinder(g.radius + padding, g.length + 2 * padding))
                    objects.append(fcl.CollisionObject(geom, _transform(poses[link.name] * shape.X_LS)))
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        self._manager.registerObjects(objects)
        self._manager.setup()
        self._objects = objects  # the manager holds raw pointers: keep the objects alive

    def collides(self, gripper: GripperModel, X_WG: pin.SE3) -> bool:
        """Does the gripper (fingers open) at ``X_WG`` touch any scene shape?"""
        hand = [fcl.CollisionObject(g, _transform(X_WG)) for g in gripper.fcl_geometries]
        manager = fcl.DynamicAABBTreeCollisionManager()
        manager.registerObjects(hand)
        manager.setup()
        data = fcl.CollisionData()
        manager.collide(self._manager, data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)

