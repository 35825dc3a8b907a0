"""Recording a run: captioned frames at a fixed rate of simulated time, written as a GIF or MP4.

Why an observer of the world rather than of a controller: every motion (head, policy, tail) steps
physics through ``World.step_physics``, so one hook sees the whole run whichever layer drives it. The
camera follows ``World.activity.part`` (the part being worked; an overview when none) and the caption
says ``World.activity``'s step and phase and the simulated time (see :mod:`cip_tamp.world.filming`).

Cost: a frame takes ~30-40 ms of CPU to render whatever its size (the arm's meshes dominate) and
~5-10 ms to encode, several times the physics of the 0.2 s it shows. So when the world's scene is its
domain's scene for its seed (a run's always is), the frames are rendered by a worker process
(:mod:`cip_tamp.world.film_worker`) that rebuilds the scene and is sent only joint positions, camera
and caption; otherwise, or with ``background=False``, here. ``cip-tamp bench world`` measures what a
recording costs a kitchen run (``record_ratio``).
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from typing_extensions import Self

from cip_tamp.atomic import write_bytes
from cip_tamp.errors import CipTampError
from cip_tamp.world.camera import CameraSpec
from cip_tamp.world.filming import caption, encode, frame, overview_camera, part_camera
from cip_tamp.world.world import World


def _rebuildable(world: World) -> bool:
    """Whether a worker can rebuild this exact scene from files: the domain's sample for the seed."""
    domain = world.domain
    return bool(domain is not None and domain.source and world.robot.spec.source
                and domain.sample_scene(world.scene.seed) == world.scene)


class Recorder:
    """Collects frames every ``1 / fps`` s of simulated time while attached to a world; a fixed
    ``camera`` if given, else one aimed at the part being worked."""

    def __init__(self, world: World, camera: CameraSpec | None = None, fps: float = 5.0, width: int = 320,
                 height: int = 240, background: bool | None = None) -> None:
        self.world, self.camera, self.period = world, camera, 1.0 / fps
        self.size = (width, height)
        self.frames: list[np.ndarray] = []  # rendered here (none when a worker renders them)
        self.count = 0
        self._next = world.time
        self._side = 1  # the last side the part camera looked from (left of the part first)
        self._worker: subprocess.Popen | None = None
        if background if background is not None else _rebuildable(world):
            self._worker = subprocess.Popen([sys.executable, "-m", "cip_tamp.world.film_worker"], text=True,
                                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            self._send({"domain": world.domain.source, "seed": world.scene.seed, "robot": world.robot.spec.source})

    def _send(self, message: dict) -> None:
        try:
            self._worker.stdin.write(json.dumps(message) + "\n")
        except BrokenPipeError:
            self._finish()

    def _finish(self) -> str:
        """Close the worker's input and wait for it; its answer, or an error with its last words."""
        out, err = self._worker.communicate()
        if self._worker.returncode != 0 or not out.startswith("ok"):
            last = err.strip().splitlines()[-1] if err.strip() else f"exit code {self._worker.returncode}"
            raise CipTampError(f"the recording's renderer process failed: {last}")
        return out

    def _camera(self) -> CameraSpec:
        if self.camera is not None:
            return self.camera
        part = self.world.activity.part
        if part is None:
            return overview_camera(self.world, *self.size)
        cam, self._side = part_camera(self.world, part, self._side, *self.size)
        return cam

    def __call__(self, world: World) -> None:
        if world.time + 1e-9 < self._next:
            return
        self._next += self.period
        self.count += 1
        cam, lines = self._camera(), caption(world)
        if self._worker is None:
            self.frames.append(frame(world, cam, lines))
            return
        self._send({"robot": world.robot.joint_positions(),
                    "objects": {name: obj.joint_positions() for name, obj in world.objects.items()},
                    "camera": dataclasses.asdict(cam), "caption": lines})

    def __enter__(self) -> Self:
        self.world.observers.append(self)
        return self

    def __exit__(self, *exc) -> None:
        self.world.observers.remove(self)

    def save(self, path: Path | str) -> Path:
        """Write the frames (``.gif`` or ``.mp4`` by suffix) atomically; returns the path. With a worker,
        waits for it to render what it was sent."""
        path = Path(path)
        if not self.count:
            raise ValueError("no frames were recorded")
        if self._worker is None:
            write_bytes(path, encode(self.frames, path.suffix.lower(), self.period))
            return path
        self._send({"save": str(path.resolve()), "period": self.period})
        self._finish()
        return path
