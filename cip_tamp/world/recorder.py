"""Recording a run: camera frames at a fixed rate of simulated time, written as a GIF or MP4.

Why an observer of the world rather than of a controller: every motion (head, policy, tail) steps
physics through ``World.step_physics``, so one hook sees the whole run whichever layer drives it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from typing_extensions import Self

from cip_tamp.atomic import write_bytes
from cip_tamp.world.camera import CameraSpec
from cip_tamp.world.world import World


def overview_camera(world: World, width: int = 320, height: int = 240) -> CameraSpec:
    """A view from behind and beside the robot, looking at the scene's objects."""
    centre = np.mean([o.X_WO.translation for o in world.scene.objects], axis=0)
    eye = centre + np.array([-0.9, -1.0, 0.6])
    return CameraSpec(tuple(eye), tuple(centre + np.array([-0.3, 0.0, 0.1])), width=width, height=height,
                      fov_deg=50.0)


class Recorder:
    """Collects RGB frames every ``1 / fps`` s of simulated time while attached to a world."""

    def __init__(self, world: World, camera: CameraSpec | None = None, fps: float = 10.0) -> None:
        self.world, self.camera, self.period = world, camera or overview_camera(world), 1.0 / fps
        self.frames: list[np.ndarray] = []
        self._next = world.time

    def __call__(self, world: World) -> None:
        if world.time + 1e-9 >= self._next:
            self.frames.append(world.render(self.camera).rgb)
            self._next += self.period

    def __enter__(self) -> Self:
        self.world.observers.append(self)
        return self

    def __exit__(self, *exc) -> None:
        self.world.observers.remove(self)

    def save(self, path: Path | str) -> Path:
        """Write the frames (``.gif`` or ``.mp4`` by suffix) atomically; returns the path."""
        import imageio.v3 as iio

        path = Path(path)
        if not self.frames:
            raise ValueError("no frames were recorded")
        extension = path.suffix.lower()
        if extension == ".gif":
            data = iio.imwrite("<bytes>", np.stack(self.frames), extension=".gif",
                               duration=int(1000 * self.period), loop=0)
        else:
            data = iio.imwrite("<bytes>", np.stack(self.frames), extension=extension, fps=1.0 / self.period)
        write_bytes(path, data)
        return path
