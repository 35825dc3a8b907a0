"""Whether the objects of a scene keep clear of each other in every state their parts can be in.

Why: PyBullet does not push two fixed cabinets apart, so a scene that draws them into each other loads
without complaint and the first door that swings into the neighbour gets stuck or flung -- a failure
blamed on the skill. Several cabinets in one scene (the composition families) must keep a gap between
their carcasses and between each part's travel and the other objects; this checks it from the same
shapes the world loads (the surface points of :mod:`cip_tamp.scene.sweep`).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cip_tamp.scene.articulation import Link
from cip_tamp.scene.domain import Scene, SceneObject
from cip_tamp.scene.sweep import inside_any, surface_points

# Of each part's travel, every combination over both objects' parts: the ends (an open door reaches furthest
# out past its hinge, a drawer furthest out of its carcass) and the middle of a door's swing.
FRACTIONS = (0.0, 0.5, 1.0)


@dataclass(frozen=True)
class _Posed:
    """One link at one pose: its surface points in the world and the sphere around them."""

    link: Link
    X_WL: pin.SE3
    points: np.ndarray
    centre: np.ndarray
    radius: float


def _posed(obj: SceneObject, q: dict[str, float], local: dict[str, np.ndarray],
           seen: dict[tuple, _Posed]) -> list[_Posed]:
    """The object's links at joint positions ``q``; a link at a pose ``seen`` before is that same one (a
    carcass is posed once for every state of its parts, so its tests are made once)."""
    out = []
    for name, X_WL in obj.link_poses(q).items():
        if name not in local:
            continue
        key = (obj.name, name, *np.round(X_WL.homogeneous, 9).ravel())
        if key not in seen:
            points = local[name] @ X_WL.rotation.T + X_WL.translation
            centre = points.mean(axis=0)
            seen[key] = _Posed(obj.articulation.link(name), X_WL, points, centre,
                               float(np.max(np.linalg.norm(points - centre, axis=1))))
        out.append(seen[key])
    return out


def _states(obj: SceneObject) -> list[dict[str, float]]:
    """Every combination of the object's parts at :data:`FRACTIONS` (joint name -> position)."""
    parts = obj.articulation.parts
    return [{p.joint: p.closed + f * (p.open - p.closed) for p, f in zip(parts, combo, strict=True)}
            for combo in itertools.product(FRACTIONS, repeat=len(parts))]


def _near(la: _Posed, lb: _Posed, margin: float) -> bool:
    """Whether two posed links come within ``margin`` (each one's points in the other's grown shapes;
    links whose spheres are further apart are not tested)."""
    if np.linalg.norm(la.centre - lb.centre) > la.radius + lb.radius + margin:
        return False
    return (inside_any([lb.link], {lb.link.name: lb.X_WL}, la.points, margin)
            or inside_any([la.link], {la.link.name: la.X_WL}, lb.points, margin))


def clashes(scene: Scene, margin: float = 0.01) -> list[str]:
    """The pairs of objects that come within ``margin`` (m) of each other in some state of their parts,
    one line each naming the state: empty for a sound scene. Parts of one object are the world's concern
    (they are declared to collide, so a closed door blocks its drawer)."""
    local = {link.name: surface_points([link], {link.name: pin.SE3.Identity()})
             for obj in scene.objects for link in obj.articulation.links if link.shapes}
    seen: dict[tuple, _Posed] = {}
    posed = {obj.name: [(q, _posed(obj, q, local, seen)) for q in _states(obj)] for obj in scene.objects}
    tested: dict[tuple[int, int], bool] = {}

    def near(la: _Posed, lb: _Posed) -> bool:
        if (id(la), id(lb)) not in tested:
            tested[id(la), id(lb)] = _near(la, lb, margin)
        return tested[id(la), id(lb)]

    found = []
    for a, b in itertools.combinations(scene.objects, 2):
        for (qa, pa), (qb, pb) in itertools.product(posed[a.name], posed[b.name]):
            if any(near(la, lb) for la, lb in itertools.product(pa, pb)):
                state = ", ".join(f"{j} {q:.2f}" for j, q in {**qa, **qb}.items())
                found.append(f"seed {scene.seed}: {a.name} and {b.name} come within {margin * 100:.0f} cm "
                             f"({state})")
                break
    return found
