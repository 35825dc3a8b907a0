"""Segmented point clouds of one part, merged over several camera views, with surface normals.

Why several views: one camera sees a bar handle's front and one side; the closing-region and
gripper-collision checks need the other side too, and the hand must be kept out of whatever any
camera saw. Normals come from the principal axes of each point's neighbourhood and are turned towards
the camera that saw the point, so "into the surface" is known without a model of the part.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from cip_tamp.errors import CipTampError
from cip_tamp.schema import require
from cip_tamp.world import CameraSpec, World


class PerceptionError(CipTampError):
    """The cameras did not see what perception needs (e.g. no point of the part)."""


@dataclass(frozen=True)
class CloudConfig:
    """Camera resolution and distance (when the cameras are placed for you), merging and normals."""

    width: int = 320
    height: int = 240
    distance: float = 0.5  # camera to the part (m)
    voxel: float = 0.0025  # merged points of the part closer than this are one point (m)
    scene_voxel: float = 0.005  # the same for the rest of the scene (obstacles only)
    neighbours: int = 12  # points per normal estimate
    scene_radius: float = 0.25  # scene points kept within this distance of the part (m)

    def __post_init__(self) -> None:
        require(self.width > 0 and self.height > 0, "width", "image size must be positive")
        for name in ("distance", "voxel", "scene_voxel", "scene_radius"):
            require(getattr(self, name) > 0, name, "expected a positive length in metres")
        require(self.neighbours >= 3, "neighbours", "a plane needs at least 3 points")


class PartCloud(NamedTuple):
    """World-frame points of one part link and of everything else the cameras saw near it."""

    points: np.ndarray  # (N, 3) the part link
    normals: np.ndarray  # (N, 3) unit, towards the camera that saw the point
    scene: np.ndarray  # (M, 3) other non-robot points within ``scene_radius`` (obstacles for the hand)
    viewpoints: np.ndarray  # (V, 3) camera positions


def voxel_downsample(points: np.ndarray, voxel: float, labels: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """One point per occupied voxel (the mean of its points) and the label of its first point."""
    labels = np.zeros(len(points), dtype=int) if labels is None else labels
    if len(points) == 0:
        return points.reshape(0, 3), labels[:0]
    keys = np.floor(points / voxel).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    sums = np.zeros((len(first), 3))
    np.add.at(sums, inverse, points)
    return sums / np.bincount(inverse)[:, None], labels[first]


def estimate_normals(points: np.ndarray, viewpoints: np.ndarray, view: np.ndarray, k: int) -> np.ndarray:
    """Unit normals: the least-variance axis of the ``k`` nearest points, turned towards ``viewpoints[view]``."""
    k = min(k, len(points))
    _, idx = cKDTree(points).query(points, k=k)
    nbrs = points[idx.reshape(len(points), k)]
    centred = nbrs - nbrs.mean(axis=1, keepdims=True)
    _, vecs = np.linalg.eigh(np.einsum("nki,nkj->nij", centred, centred))
    normals = vecs[:, :, 0]
    flip = np.einsum("ni,ni->n", normals, viewpoints[view] - points) < 0
    normals[flip] *= -1
    return normals


def perceive_part(world: World, obj: str, link: str, cameras: list[CameraSpec] | None = None,
                  config: CloudConfig = CloudConfig()) -> PartCloud:
    """Render every camera (default: the world's two views of the link), segment the link and the
    non-robot scene, merge the views voxel by voxel and estimate normals."""
    cams = cameras if cameras is not None else world.views_of(obj, link, config.distance, config.width, config.height)
    body, index = world.object(obj).body, world.object(obj).index.link(link)
    part, labels, scene = [], [], []
    for v, cam in enumerate(cams):
        im = world.render(cam)
        target = (im.body == body) & (im.link == index)
        other = (im.body >= 0) & (im.body != world.robot.body) & ~target
        part.append(im.points[target])
        labels.append(np.full(int(target.sum()), v))
        scene.append(im.points[other])
    points, view = voxel_downsample(np.concatenate(part), config.voxel, np.concatenate(labels))
    if len(points) < config.neighbours:
        raise PerceptionError(f"{len(points)} points of {obj}/{link} seen from {len(cams)} cameras; "
                              f"need at least {config.neighbours} (is the link in view?)")
    viewpoints = np.array([c.eye for c in cams], dtype=float)
    scene_pts, _ = voxel_downsample(np.concatenate(scene), config.scene_voxel)
    near = np.linalg.norm(scene_pts - points.mean(axis=0), axis=1) < config.scene_radius
    return PartCloud(points, estimate_normals(points, viewpoints, view, config.neighbours), scene_pts[near], viewpoints)
