"""GPD-style grasp candidates on a part's point cloud.

At sampled surface points the neighbourhood's principal axes give a local frame: the approach (+z)
goes into the surface along the least-variance axis (signed by the normals), the hand's x lies along
the most-variance axis (a handle's length) and the fingers close along y, across the thinnest
in-surface direction. Rotations about the approach and offsets along it make the candidates; one is
kept only if the closing region holds enough points, some of them facing each pad within the friction
cone (GPD's antipodal test: the pads squeeze the part instead of sliding off an edge), and the hand
and open fingers touch neither the cloud nor the scene's shapes. Why sampled, not fitted: nothing here knows the part is a bar.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from cip_tamp.perception.cloud import PartCloud
from cip_tamp.perception.gripper import GripperModel
from cip_tamp.perception.obstacles import SceneObstacles
from cip_tamp.schema import require


@dataclass(frozen=True)
class CandidateConfig:
    samples: int = 60  # surface points a frame is built at
    radius: float = 0.02  # neighbourhood of a frame (m)
    rotations_deg: tuple[float, ...] = (-20.0, 0.0, 20.0)  # about the approach axis
    depths: tuple[float, ...] = (0.006, 0.012)  # TCP beyond the surface point along the approach (m)
    min_points: int = 15  # cloud points required in the closing region
    friction_cone_deg: float = 25.0  # antipodal test; pads 1.0 × handles 0.5 in PyBullet: atan 0.5 = 26.6°
    min_contacts: int = 3  # closing-region points facing each pad within the cone
    margin: float = 0.002  # clearance between the hand and cloud points (m)
    min_neighbours: int = 8
    seed: int = 0

    def __post_init__(self) -> None:
        require(self.samples >= 1, "samples", "expected at least 1")
        require(self.radius > 0, "radius", "expected a positive radius in metres")
        require(len(self.rotations_deg) >= 1, "rotations_deg", "expected at least one angle")
        require(len(self.depths) >= 1, "depths", "expected at least one depth")
        require(self.min_points >= 1, "min_points", "expected at least 1")
        require(0.0 < self.friction_cone_deg < 90.0, "friction_cone_deg", "expected an angle in (0, 90) degrees")
        require(self.min_contacts >= 1, "min_contacts", "expected at least 1")
        require(self.margin >= 0, "margin", "expected a non-negative clearance")
        require(self.min_neighbours >= 3, "min_neighbours", "a frame needs at least 3 points")


class GraspCandidate(NamedTuple):
    X_WG: pin.SE3  # TCP pose in the world: approach +z, closing along y
    width: float  # extent of the closing-region points along the closing axis (m)
    points: int  # cloud points in the closing region


class CandidateSet(NamedTuple):
    candidates: list[GraspCandidate]
    sampled: int  # candidate poses generated
    rejected: dict[str, int]  # why the others were dropped: closing_region, antipodal, cloud_collision, scene_collision


def local_frame(neighbourhood: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Rotation [x y z] from the neighbourhood's principal axes: z into the surface, x along its length."""
    centred = neighbourhood - neighbourhood.mean(axis=0)
    _, vecs = np.linalg.eigh(centred.T @ centred)
    z = vecs[:, 0] * -np.sign(vecs[:, 0] @ normals.sum(axis=0) or 1.0)
    x = vecs[:, 2] - (vecs[:, 2] @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _poses(cloud: PartCloud, config: CandidateConfig) -> list[pin.SE3]:
    """Every candidate pose: sampled points × rotations about the approach × depths."""
    rng = np.random.default_rng(config.seed)
    tree = cKDTree(cloud.points)
    picks = rng.choice(len(cloud.points), size=min(config.samples, len(cloud.points)), replace=False)
    poses = []
    for i in picks:
        idx = tree.query_ball_point(cloud.points[i], config.radius)
        if len(idx) < config.min_neighbours:
            continue
        nbrs = cloud.points[idx]
        R = local_frame(nbrs, cloud.normals[idx])
        y = R[:, 1]
        centre = cloud.points[i] + ((nbrs.mean(axis=0) - cloud.points[i]) @ y) * y  # centred between the fingers
        for angle in np.radians(config.rotations_deg):
            Rg = R @ _rz(angle)
            poses += [pin.SE3(Rg, centre + d * Rg[:, 2]) for d in config.depths]
    return poses


def sample_candidates(cloud: PartCloud, gripper: GripperModel, config: CandidateConfig = CandidateConfig(),
                      obstacles: SceneObstacles | None = None) -> CandidateSet:
    """Candidates that pass the closing-region, cloud-collision and (if given) scene-collision checks."""
    poses = _poses(cloud, config)
    everything = cKDTree(np.concatenate([cloud.points, cloud.scene]))
    rejected = {"closing_region": 0, "antipodal": 0, "cloud_collision": 0, "scene_collision": 0}
    cos_cone = np.cos(np.radians(config.friction_cone_deg))
    kept = []
    for X_WG in poses:
        R, t = X_WG.rotation, X_WG.translation
        part_G = (cloud.points - t) @ R
        inside = gripper.in_closing_region(part_G)
        if inside.sum() < config.min_points:
            rejected["closing_region"] += 1
            continue
        facing = cloud.normals[inside] @ R[:, 1]  # +1: faces the +y pad
        if min((facing >= cos_cone).sum(), (facing <= -cos_cone).sum()) < config.min_contacts:
            rejected["antipodal"] += 1
            continue
        if gripper.touches(everything, X_WG, config.margin):
            rejected["cloud_collision"] += 1
            continue
        if obstacles is not None and obstacles.collides(gripper, X_WG):
            rejected["scene_collision"] += 1
            continue
        span = part_G[inside, 1]
        kept.append(GraspCandidate(X_WG, float(span.max() - span.min()), int(inside.sum())))
    return CandidateSet(kept, len(poses), rejected)
