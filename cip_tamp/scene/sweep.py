"""Where a part's closing sweep is stopped by another part, computed from the scene's own geometry.

Why geometry and not a measured threshold: "the open drawer stops the door from closing" depends on how
far the drawer sticks out, where the hinge is and how wide the door is -- a number measured for one
cabinet is wrong for the next size. The shapes the world loads (:mod:`cip_tamp.scene.articulation`)
already say all of it, so the moving part is swept from its open end towards closed and the first pose
in which its links meet the other part's surface points is where it stops (tests/test_predicates.py
checks this against PyBullet).
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import product

import numpy as np
import pinocchio as pin

from cip_tamp.scene.articulation import Box, Cylinder, Link, Part
from cip_tamp.scene.domain import SceneObject

COARSE_STEPS = 50  # the sweep is scanned at 2 % of travel, then the first contact is bisected
REFINE_STEPS = 12  # to 2 % / 2**12 of travel (0.005 deg of a 105 deg door)
_GRID = np.linspace(-0.5, 0.5, 5)


def _shape_points(geometry: Box | Cylinder) -> np.ndarray:
    """Points on the surface of one shape, in its frame: a 5 x 5 grid on every face (the ends of a cylinder
    by a ring of 12 at each of 5 heights) -- corners and edges are where parts meet first."""
    if isinstance(geometry, Box):
        grid = np.array([p for p in product(_GRID, repeat=3) if np.max(np.abs(p)) == 0.5])
        return grid * np.asarray(geometry.size)
    angles = np.linspace(0.0, 2 * np.pi, 12, endpoint=False)
    return np.array([(geometry.radius * np.cos(a), geometry.radius * np.sin(a), z * geometry.length)
                     for a in angles for z in _GRID])


def _surface_points(links: list[Link], poses: Mapping[str, pin.SE3]) -> np.ndarray:
    """World points on the surfaces of ``links`` posed at ``poses``."""
    out = []
    for link in links:
        for s in link.shapes:
            X_WS = poses[link.name] * s.X_LS
            out.append(_shape_points(s.geometry) @ X_WS.rotation.T + X_WS.translation)
    return np.concatenate(out) if out else np.zeros((0, 3))


def _inside(geometry: Box | Cylinder, p_S: np.ndarray) -> bool:
    if isinstance(geometry, Box):
        return bool(np.any(np.all(np.abs(p_S) < np.asarray(geometry.size) / 2, axis=1)))
    radial = np.linalg.norm(p_S[:, :2], axis=1) < geometry.radius
    return bool(np.any(radial & (np.abs(p_S[:, 2]) < geometry.length / 2)))


def _touches(links: list[Link], poses: Mapping[str, pin.SE3], points_W: np.ndarray) -> bool:
    for link in links:
        for s in link.shapes:
            X_SW = (poses[link.name] * s.X_LS).inverse()
            if _inside(s.geometry, points_W @ X_SW.rotation.T + X_SW.translation):
                return True
    return False


def closing_stop(moving: tuple[SceneObject, Part], obstacle: tuple[SceneObject, Part],
                 positions: Mapping[str, float]) -> float:
    """The fraction of ``moving``'s travel (0 = closed) at which closing it from its open end stops against
    ``obstacle``, every other joint at ``positions`` (joint name → position, missing = 0); 0 if nothing
    stops it. A part whose open end already meets the obstacle stops there (1)."""
    (m_obj, m_part), (o_obj, o_part) = moving, obstacle
    q = {name: positions.get(name, 0.0) for name in (j.name for j in m_obj.articulation.movable_joints)}
    q_o = {name: positions.get(name, 0.0) for name in (j.name for j in o_obj.articulation.movable_joints)}
    points = _surface_points([o_obj.articulation.link(n) for n in o_obj.articulation.subtree(o_part.link)],
                             o_obj.link_poses(q_o))
    links = [m_obj.articulation.link(n) for n in m_obj.articulation.subtree(m_part.link)]

    def hits(fraction: float) -> bool:
        at = dict(q, **{m_part.joint: m_part.closed + fraction * (m_part.open - m_part.closed)})
        return _touches(links, m_obj.link_poses(at), points)

    free = 1.0
    for k in range(COARSE_STEPS, -1, -1):
        if hits(k / COARSE_STEPS):
            break
        free = k / COARSE_STEPS
    else:
        return 0.0
    if free == 1.0 and hits(1.0):
        return 1.0
    contact = free - 1.0 / COARSE_STEPS
    for _ in range(REFINE_STEPS):
        mid = (free + contact) / 2
        free, contact = (free, mid) if hits(mid) else (mid, contact)
    return free
