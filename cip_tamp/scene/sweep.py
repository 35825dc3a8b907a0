"""Where a part moving along its travel is stopped by another part, computed from the scene's own geometry.

Why geometry and not a measured threshold: "the open drawer stops the door from closing" depends on how
far the drawer sticks out, where the hinge is and how wide the door is -- a number measured for one
cabinet is wrong for the next size. The shapes the world loads (:mod:`cip_tamp.scene.articulation`)
already say all of it, so the moving part is swept from one end of its travel towards the other and the
first pose in which its links meet the other part's surface points is where it stops (tests/test_predicates.py
checks this against PyBullet).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache

import numpy as np
import pinocchio as pin

from cip_tamp.scene.articulation import Box, Cylinder, Link, Part
from cip_tamp.scene.domain import SceneObject

COARSE_STEPS = 50  # the sweep is scanned at 2 % of travel, then the first contact is bisected
REFINE_STEPS = 12  # to 2 % / 2**12 of travel (0.005 deg of a 105 deg door)
SPACING = 0.01  # m between surface points: finer than the thinnest panel, so no edge slips through one


def _grid(length: float) -> np.ndarray:
    return np.linspace(-0.5, 0.5, max(2, int(np.ceil(length / SPACING)) + 1))


@lru_cache(maxsize=256)
def _shape_points(geometry: Box | Cylinder) -> np.ndarray:
    """Points on the surface of one shape, in its frame, at most ``SPACING`` apart (a cylinder: rings)."""
    if isinstance(geometry, Box):
        size = np.asarray(geometry.size)
        grid = np.stack(np.meshgrid(*(_grid(n) for n in size), indexing="ij"), -1).reshape(-1, 3)
        return grid[np.any(np.abs(grid) == 0.5, axis=1)] * size
    ring = max(12, int(np.ceil(2 * np.pi * geometry.radius / SPACING)))
    angle, z = np.meshgrid(np.linspace(0.0, 2 * np.pi, ring, endpoint=False),
                           _grid(geometry.length) * geometry.length)
    return np.stack([geometry.radius * np.cos(angle), geometry.radius * np.sin(angle), z], -1).reshape(-1, 3)


def surface_points(links: list[Link], poses: Mapping[str, pin.SE3]) -> np.ndarray:
    """World points on the surfaces of ``links`` posed at ``poses``."""
    out = []
    for link in links:
        for s in link.shapes:
            X_WS = poses[link.name] * s.X_LS
            out.append(_shape_points(s.geometry) @ X_WS.rotation.T + X_WS.translation)
    return np.concatenate(out) if out else np.zeros((0, 3))


def _inside(geometry: Box | Cylinder, p_S: np.ndarray, margin: float) -> bool:
    if isinstance(geometry, Box):
        return bool(np.any(np.all(np.abs(p_S) < np.asarray(geometry.size) / 2 + margin, axis=1)))
    radial = np.linalg.norm(p_S[:, :2], axis=1) < geometry.radius + margin
    return bool(np.any(radial & (np.abs(p_S[:, 2]) < geometry.length / 2 + margin)))


def inside_any(links: list[Link], poses: Mapping[str, pin.SE3], points_W: np.ndarray,
               margin: float = 0.0) -> bool:
    """Whether any of the world points lies inside one of the links' shapes grown by ``margin``."""
    for link in links:
        for s in link.shapes:
            X_SW = (poses[link.name] * s.X_LS).inverse()
            if _inside(s.geometry, points_W @ X_SW.rotation.T + X_SW.translation, margin):
                return True
    return False


def _posed(points_L: Mapping[str, np.ndarray], X_FL: Mapping[str, pin.SE3]) -> np.ndarray:
    """Each link's points (in its frame) in frame F, the link at ``X_FL``."""
    return np.concatenate([pts @ X_FL[n].rotation.T + X_FL[n].translation for n, pts in points_L.items()])


def _reach(moving: tuple[SceneObject, Part], q: Mapping[str, float],
           points_L: Mapping[str, np.ndarray]) -> tuple[np.ndarray, float]:
    """A ball every pose of the moving part stays inside: its points keep their distance from the joint
    origin while it turns (plus the travel, if it slides). Returns (centre, radius) in the world."""
    obj, part = moving
    joint = obj.articulation.joint(part.joint)
    poses = obj.link_poses(q)
    X_WJ = poses[joint.parent] * joint.X_PJ
    X_JW = X_WJ.inverse()
    radius = float(np.max(np.linalg.norm(_posed(points_L, {n: X_JW * poses[n] for n in points_L}), axis=1)))
    radius += abs(part.open - part.closed) if joint.type == "prismatic" else 0.0
    return X_WJ.translation, radius + SPACING


def _links(placed: tuple[SceneObject, Part]) -> list[Link]:
    """The part's moving link and everything it carries (its handle)."""
    obj, part = placed
    return [obj.articulation.link(n) for n in obj.articulation.subtree(part.link)]


def sweep_stop(moving: tuple[SceneObject, Part], obstacle: tuple[SceneObject, Part],
               positions: Mapping[str, float], opening: bool) -> float:
    """The fraction of ``moving``'s travel (0 = closed, 1 = open) at which moving it from one end towards
    the other -- from closed if ``opening``, else from open -- stops against ``obstacle``, every other joint
    at ``positions`` (joint name → position, missing = 0): the far end if nothing stops it, the start if
    it cannot move at all."""
    (m_obj, m_part), (o_obj, _) = moving, obstacle
    q_m = {j.name: positions.get(j.name, 0.0) for j in m_obj.articulation.movable_joints}
    q_o = {j.name: positions.get(j.name, 0.0) for j in o_obj.articulation.movable_joints}
    o_links, o_poses = _links(obstacle), o_obj.link_poses(q_o)
    o_points, m_links = surface_points(o_links, o_poses), _links(moving)
    o_centre = o_points.mean(axis=0)  # a ball holding the obstacle (its shapes are convex: inside their points' ball)
    o_radius = float(np.max(np.linalg.norm(o_points - o_centre, axis=1))) + SPACING
    m_points_L = {link.name: surface_points([link], {link.name: pin.SE3.Identity()}) for link in m_links}
    start, end = (0.0, 1.0) if opening else (1.0, 0.0)
    centre, radius = _reach(moving, q_m, m_points_L)
    o_points = o_points[np.linalg.norm(o_points - centre, axis=1) <= radius]  # the rest it never meets
    if not len(o_points):  # a cheap test that skips parts of other objects
        return end

    def hits(fraction: float) -> bool:
        """Either part's surface points inside the other's shapes, ``moving`` at ``fraction``."""
        at = m_part.closed + fraction * (m_part.open - m_part.closed)
        m_poses = m_obj.link_poses(dict(q_m, **{m_part.joint: at}))
        if inside_any(m_links, m_poses, o_points):
            return True
        m_points = _posed(m_points_L, m_poses)
        near = m_points[np.linalg.norm(m_points - o_centre, axis=1) <= o_radius]
        return bool(len(near)) and inside_any(o_links, o_poses, near)

    if hits(start):
        return start
    free = start
    for k in range(1, COARSE_STEPS + 1):
        ahead = start + (end - start) * k / COARSE_STEPS
        if hits(ahead):
            break
        free = ahead
    else:
        return end
    for _ in range(REFINE_STEPS):
        mid = (free + ahead) / 2
        free, ahead = (free, mid) if hits(mid) else (mid, ahead)
    return free
