"""Recording a run: captioned frames at a fixed rate of simulated time, written as a GIF or MP4.

Why an observer of the world rather than of a controller: every motion (head, policy, tail) steps
physics through ``World.step_physics``, so one hook sees the whole run whichever layer drives it. The
camera follows ``World.activity.part`` (the part being worked; an overview when none) and the caption
says ``World.activity``'s step and phase and the simulated time (see :mod:`cip_tamp.world.filming`).

Cost: frames are drawn from a :class:`~cip_tamp.world.stand_in.StandIn` (the robot with its collision
meshes: ~10 ms a frame instead of ~40 ms) at 5 frames per simulated second, plus ~8 ms each to encode.
``cip-tamp bench world`` measures what a recording costs kitchen runs (``record_ratio``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from typing_extensions import Self

from cip_tamp.atomic import write_bytes
from cip_tamp.world.camera import CameraSpec
from cip_tamp.world.filming import caption, encode, frame, overview_camera, part_camera
from cip_tamp.world.stand_in import StandIn
from cip_tamp.world.world import World


class Recorder:
    """Collects frames every ``1 / fps`` s of simulated time while attached to a world; a fixed
    ``camera`` if given, else one aimed at the part being worked."""

    def __init__(self, world: World, camera: CameraSpec | None = None, fps: float = 5.0, width: int = 320,
                 height: int = 240) -> None:
        self.world, self.camera, self.period = world, camera, 1.0 / fps
        self.size = (width, height)
        self.frames: list[np.ndarray] = []
        self._next = world.time
        self._side = 1  # the last side the part camera looked from (left of the part first)
        self._stand_in: StandIn | None = None

    @property
    def count(self) -> int:
        return len(self.frames)

    def _camera(self) -> CameraSpec:
        if self.camera is not None:
            return self.camera
        part = self.world.activity.part
        if part is None:
            return overview_camera(self.world, *self.size)
        cam, self._side = part_camera(self.world, part, self._side, *self.size)
        return cam

    def __call__(self, world: World) -> None:
        if world.time + 1e-9 >= self._next:
            self._next += self.period
            self.frames.append(frame(self._stand_in.pose_like(world), self._camera(), caption(world)))

    def __enter__(self) -> Self:
        self._stand_in = StandIn(self.world)
        self.world.observers.append(self)
        return self

    def __exit__(self, *exc) -> None:
        self.world.observers.remove(self)
        self._stand_in.close()
        self._stand_in = None

    def save(self, path: Path | str) -> Path:
        """Write the frames (``.gif`` or ``.mp4`` by suffix) atomically; returns the path."""
        path = Path(path)
        if not self.frames:
            raise ValueError("no frames were recorded")
        write_bytes(path, encode(self.frames, path.suffix.lower(), self.period))
        return path
