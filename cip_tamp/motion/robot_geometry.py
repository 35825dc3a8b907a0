"""The robot's collision geometry: every URDF collision mesh replaced by its convex hull.

Why hulls: PyBullet collides a mesh of a moving body as its convex hull, and a triangle mesh (BVH) in
fcl or coal only reports surface crossings -- a box fully inside a link would read as free. Both
collision backends are built from these same hull vertices, so they can only differ in arithmetic.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import trimesh

from cip_tamp.robot import RobotModel


@dataclass(frozen=True)
class RobotHull:
    """One convex piece: ``link`` is the URDF link it belongs to, ``X_JG`` its pose in joint ``joint``."""

    name: str
    link: str
    joint: int
    frame: int
    X_JG: pin.SE3
    vertices: np.ndarray  # (n, 3), in the geometry frame, scaled
    faces: np.ndarray  # (m, 3) triangle indices into ``vertices``


@lru_cache(maxsize=32)
def _hull(mesh_path: str, scale: tuple[float, float, float], margin: float) -> tuple[np.ndarray, np.ndarray]:
    points = np.asarray(trimesh.load(mesh_path, force="mesh").vertices) * np.asarray(scale)
    if margin > 0:  # Minkowski sum with an icosahedron whose inscribed sphere has radius ``margin``
        ico = trimesh.creation.icosahedron().vertices
        ico *= margin / _ICOSAHEDRON_INRADIUS / np.linalg.norm(ico, axis=1)[:, None]
        points = (points[:, None, :] + ico[None]).reshape(-1, 3)
    hull = trimesh.convex.convex_hull(points)
    return np.asarray(hull.vertices), np.asarray(hull.faces)


_ICOSAHEDRON_INRADIUS = 0.7946544722917661  # of the unit-circumradius icosahedron


def robot_hulls(robot: RobotModel, margin: float = 0.0) -> tuple[RobotHull, ...]:
    """Hulls of every collision mesh of ``robot``'s URDF, in URDF order (meshes only), grown by ``margin``.

    PyBullet collides a hull with a margin (contact begins ``margin`` before the surfaces touch); growing
    our hulls by the same amount is what makes "free here" mean "no contact there"."""
    urdf = Path(robot.spec.urdf_path)
    gmodel = pin.buildGeomFromUrdf(robot.model, str(urdf), pin.GeometryType.COLLISION, package_dirs=[str(urdf.parent)])
    hulls = []
    for go in gmodel.geometryObjects:
        if not go.meshPath:
            raise NotImplementedError(f"collision geometry '{go.name}' is not a mesh; only meshes are supported")
        vertices, faces = _hull(go.meshPath, tuple(float(s) for s in go.meshScale), margin)
        link = robot.model.frames[go.parentFrame].name
        hulls.append(RobotHull(go.name, link, int(go.parentJoint), int(go.parentFrame), pin.SE3(go.placement),
                               vertices, faces))
    return tuple(hulls)
