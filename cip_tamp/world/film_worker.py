"""The recorder's renderer in a process of its own: ``python -m cip_tamp.world.film_worker``.

Why: a TinyRenderer frame costs ~30-40 ms of CPU, several times the physics of the simulated time it
shows, so rendering in the run's process made a recorded run several times slower. This process
rebuilds the same scene (domain file + seed + robot file), and per frame only poses it (joint
positions), renders, floors and captions; the run's process sends ~1 KB per frame and goes on.

Protocol, one JSON object per line on stdin: first ``{"domain", "seed", "robot"}``; then per frame
``{"robot": [q of arm and finger joints], "objects": {name: {joint: q}}, "camera": CameraSpec fields,
"caption": [lines]}``; last ``{"save": path, "period": s}``, answered by ``ok N`` on stdout once the file
is written (atomically). End of input without a save ends the process writing nothing.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from cip_tamp.atomic import write_bytes
from cip_tamp.robot.spec import load_robot_spec
from cip_tamp.scene import load_domain
from cip_tamp.world.camera import CameraSpec
from cip_tamp.world.filming import encode, frame
from cip_tamp.world.world import World


def pose(world: World, state: dict) -> None:
    """Teleport the robot's arm and fingers and every object joint to ``state``'s positions."""
    world.robot.pose(state["robot"])
    for name, joints in state["objects"].items():
        for joint, q in joints.items():
            world.object(name).set_joint(joint, q)


def main() -> int:
    header = json.loads(sys.stdin.readline())
    scene = load_domain(header["domain"]).sample_scene(header["seed"])
    with World(scene, load_robot_spec(header["robot"])) as world:
        frames = []
        for line in sys.stdin:
            message = json.loads(line)
            if "save" in message:
                path = Path(message["save"])
                write_bytes(path, encode(frames, path.suffix.lower(), message["period"]))
                print(f"ok {len(frames)}", flush=True)
                return 0
            pose(world, message)
            camera = CameraSpec(**{k: tuple(v) if isinstance(v, list) else v for k, v in message["camera"].items()})
            frames.append(frame(world, camera, message["caption"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
