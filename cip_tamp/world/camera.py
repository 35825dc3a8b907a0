"""RGB-D cameras with segmentation, and world-frame point clouds of one link.

PyBullet's TinyRenderer samples depth at pixel *corners*: unprojecting at pixel centres gave 5-25 mm
of error, the corner convention used here gives micrometres (see the dependency notes).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pybullet as p

from cip_tamp.schema import require


@dataclass(frozen=True)
class CameraSpec:
    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    width: int = 160
    height: int = 120
    fov_deg: float = 60.0
    near: float = 0.05
    far: float = 3.0

    def __post_init__(self) -> None:
        require(self.width > 0 and self.height > 0, "width", "image size must be positive")
        require(0 < self.near < self.far, "near", f"expected 0 < near < far, got {self.near}, {self.far}")


class RGBD(NamedTuple):
    rgb: np.ndarray  # (H, W, 3) uint8
    depth: np.ndarray  # (H, W) OpenGL depth buffer in [0, 1]
    body: np.ndarray  # (H, W) body id, -1 where nothing
    link: np.ndarray  # (H, W) link index, -1 for the base
    points: np.ndarray  # (H, W, 3) world coordinates of every pixel


def _matrices(client: int, cam: CameraSpec) -> tuple[list[float], list[float]]:
    view = p.computeViewMatrix(cam.eye, cam.target, cam.up, physicsClientId=client)
    proj = p.computeProjectionMatrixFOV(cam.fov_deg, cam.width / cam.height, cam.near, cam.far,
                                        physicsClientId=client)
    return view, proj


def unproject(cam: CameraSpec, view, proj, depth: np.ndarray) -> np.ndarray:
    """World coordinates (H, W, 3) of every pixel at its depth-buffer value (1: the far plane)."""
    PV = np.reshape(proj, (4, 4), order="F") @ np.reshape(view, (4, 4), order="F")
    u, v = np.meshgrid(2 * np.arange(cam.width) / cam.width - 1, 1 - 2 * (np.arange(cam.height) + 1) / cam.height)
    P = np.stack([u, v, 2 * depth - 1, np.ones_like(depth)], -1).reshape(-1, 4) @ np.linalg.inv(PV).T
    return (P[:, :3] / P[:, 3:]).reshape(cam.height, cam.width, 3)


def render(client: int, cam: CameraSpec) -> RGBD:
    view, proj = _matrices(client, cam)
    _, _, rgb, depth, seg = p.getCameraImage(cam.width, cam.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                             flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
                                             physicsClientId=client)
    rgb = np.reshape(rgb, (cam.height, cam.width, 4))[..., :3].astype(np.uint8)
    depth = np.reshape(depth, (cam.height, cam.width))
    seg = np.reshape(seg, (cam.height, cam.width)).astype(np.int64)
    body = np.where(seg >= 0, seg & 0xFFFFFF, -1)
    link = np.where(seg >= 0, (seg >> 24) - 1, -1)
    return RGBD(rgb, depth, body, link, unproject(cam, view, proj, depth))


def render_picture(client: int, cam: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """Colour (H, W, 3) and depth buffer only (a recorder's frame): no segmentation, no unprojection.
    Where nothing was hit the depth is 1."""
    view, proj = _matrices(client, cam)
    _, _, rgb, depth, _ = p.getCameraImage(cam.width, cam.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                           flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=client)
    rgb = np.reshape(rgb, (cam.height, cam.width, 4))[..., :3].astype(np.uint8)
    return rgb, np.reshape(depth, (cam.height, cam.width))


def pixel_rays(cam: CameraSpec) -> np.ndarray:
    """World directions (H, W, 3) of the rays through the pixel centres (not normalised)."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (cam.eye, cam.target, cam.up))
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    tan_y = np.tan(np.radians(cam.fov_deg) / 2)  # PyBullet's field of view is the vertical one
    x = (2 * (np.arange(cam.width) + 0.5) / cam.width - 1) * tan_y * cam.width / cam.height
    y = (1 - 2 * (np.arange(cam.height) + 0.5) / cam.height) * tan_y
    return forward + x[None, :, None] * right + y[:, None, None] * np.cross(right, forward)


def link_cloud(images: list[RGBD], body: int, link: int) -> np.ndarray:
    """World points (N, 3) of one link, merged over every view."""
    return np.concatenate([im.points[(im.body == body) & (im.link == link)] for im in images], axis=0)
