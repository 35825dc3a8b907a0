"""What a recording's frame shows: a camera on the part being worked, a floor, a caption.

Why each: a fixed overview from the robot's right had the opened door between the camera and the
drawer being pulled; PyBullet draws no ground, so the robot floated in white; and a GIF without a
caption does not say which step, phase or moment of the run a frame is.
"""

from __future__ import annotations

import io
from functools import lru_cache

import numpy as np
import pybullet as p
from PIL import Image, ImageDraw, ImageFont

from cip_tamp.world.camera import CameraSpec, pixel_rays, render_picture
from cip_tamp.world.world import World

# Eye directions in the object frame (x into the object, so -x is towards the robot), right and left of
# the target: both sides are tried, the current one first, and the first the scene does not hide wins.
SIDES = ((-1.0, -0.9, 0.75), (-1.0, 0.9, 0.75))
DISTANCE = 1.1  # m from the handle
FLOOR_TILE = 0.25  # m
FLOOR_RGB = (np.array([152, 150, 140], np.uint8), np.array([178, 176, 166], np.uint8))
CAPTION_RGB, TEXT_RGB = (32, 32, 32), (240, 240, 240)


def overview_camera(world: World, width: int, height: int) -> CameraSpec:
    """A view from behind and beside the robot, looking at the scene's objects (no part being worked)."""
    centre = np.mean([o.X_WO.translation for o in world.scene.objects], axis=0)
    eye = centre + np.array([-0.9, 1.0, 0.6])
    return CameraSpec(tuple(eye), tuple(centre + np.array([-0.3, 0.0, 0.1])), width=width, height=height,
                      fov_deg=50.0)


def _hidden(world: World, eye: np.ndarray, target: np.ndarray, part: str) -> bool:
    """Whether a link of an object other than the part's own links is first on the line of sight (the
    robot in front of the handle is what the picture is about, so it does not count)."""
    obj, pt = world.scene.part(part)
    sim = world.object(obj.name)
    own = {(sim.body, sim.index.link(name)) for name in obj.articulation.subtree(pt.link)}
    hit = p.rayTest(tuple(eye), tuple(target), physicsClientId=world.client)[0]
    return hit[0] >= 0 and hit[0] != world.robot.body and (hit[0], hit[1]) not in own


def part_camera(world: World, part: str, side: int, width: int, height: int) -> tuple[CameraSpec, int]:
    """A camera on ``part``'s handle from side ``side`` of :data:`SIDES` unless the scene hides the handle
    from there and not from the other side; returns the camera and the side used."""
    obj, pt = world.scene.part(part)
    target = world.link_pose(obj.name, pt.handle_link).translation
    R_WO = obj.X_WO.rotation
    eyes = [target + DISTANCE * R_WO @ (np.array(d) / np.linalg.norm(d)) for d in SIDES]
    order = (side, 1 - side)
    chosen = next((s for s in order if not _hidden(world, eyes[s], target, part)), side)
    return CameraSpec(tuple(eyes[chosen]), tuple(target), width=width, height=height, fov_deg=50.0), chosen


@lru_cache(maxsize=2)
def _floor(cam: CameraSpec, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Which pixels look down at the ground plane (z = 0) within ``reach`` m, and its checkered colours
    there (cached: while the camera stays put, only the mask of what is in front changes)."""
    eye, ray = np.asarray(cam.eye, dtype=float), pixel_rays(cam)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.minimum(np.where(ray[..., 2] < -1e-9, -eye[2] / ray[..., 2], np.inf), 1e3)
    seen = t * np.linalg.norm(ray, axis=-1) < reach
    light = (np.floor((eye[0] + t * ray[..., 0]) / FLOOR_TILE) + np.floor((eye[1] + t * ray[..., 1]) / FLOOR_TILE)) % 2
    return seen, np.stack(FLOOR_RGB)[light.astype(int)]


def with_floor(rgb: np.ndarray, depth: np.ndarray, cam: CameraSpec, reach: float = 8.0) -> np.ndarray:
    """The ground plane painted where the renderer hit nothing: nothing lies below the floor, so where
    something was hit it is in front of the floor."""
    seen, colours = _floor(cam, reach)
    return np.where(((depth >= 1.0 - 1e-6) & seen)[..., None], colours, rgb)


@lru_cache(maxsize=4)
def _font(size: int) -> ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def with_caption(rgb: np.ndarray, lines: list[str], size: int = 11) -> np.ndarray:
    """The frame with a dark strip below it carrying ``lines`` of text."""
    width = rgb.shape[1]
    strip = Image.new("RGB", (width, len(lines) * (size + 3) + 4), CAPTION_RGB)
    draw = ImageDraw.Draw(strip)
    for k, line in enumerate(lines):
        draw.text((4, 2 + k * (size + 3)), line, fill=TEXT_RGB, font=_font(size))
    return np.concatenate([rgb, np.asarray(strip)], axis=0)


def caption(world: World) -> list[str]:
    """The plan step, the phase and the simulated time, as the world's activity has them now."""
    act = world.activity
    return [act.step or "(no plan step)", f"{act.phase or '-'}  |  t = {world.time:5.1f} s"]


def frame(world: World, cam: CameraSpec, lines: list[str]) -> np.ndarray:
    """One frame from ``cam`` with a floor, ``lines`` of caption below the picture."""
    rgb, depth = render_picture(world.client, cam)
    return with_caption(with_floor(rgb, depth, cam), lines)


def encode(frames: list[np.ndarray], extension: str, period: float) -> bytes:
    """A GIF (``.gif``) or video (by ``extension``) of ``frames`` played at ``1 / period`` frames per second.
    GIF frames get a fast octree palette each (imageio's default quantiser took 11 ms a frame, this 2)."""
    if extension == ".gif":
        images = [Image.fromarray(f).quantize(colors=128, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
                  for f in frames]
        buffer = io.BytesIO()
        images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 * period),
                       loop=0, optimize=False)
        return buffer.getvalue()
    import imageio.v3 as iio

    return iio.imwrite("<bytes>", np.stack(frames), extension=extension, fps=1.0 / period)
