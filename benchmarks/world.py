"""World figures: physics and control throughput in the kitchen, scene load time, camera timing.

One control step = ``physics_hz / control_hz`` physics steps with the arm held by gravity compensation
plus joint PD (recomputed with pinocchio every physics step) and then every sensor but the cameras.
"""

from __future__ import annotations

import time

import numpy as np

from cip_tamp.robot.model import RobotModel
from cip_tamp.world import World


def _per_second(fn, n: int) -> float:
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return n / (time.perf_counter() - start)


def _median_s(fn, n: int) -> float:
    times = []
    for _ in range(n):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def run(quick: bool = False) -> dict:
    steps, controls, repeats = (600, 40, 3) if quick else (6000, 400, 10)
    start = time.perf_counter()
    world = World.from_domain("kitchen", seed=0)
    create_s = time.perf_counter() - start
    try:
        model = RobotModel(world.robot.spec)
        q_home = np.array(world.robot.spec.home)

        def hold(q, dq):
            return model.gravity(q) + 200.0 * (q_home - q) - 20.0 * dq

        world.set_arm_torques(model.gravity(q_home))
        physics = _per_second(world.step_physics, steps)
        world.reset()
        control = _per_second(lambda: world.step(hold), controls)
        drift = float(np.abs(world.arm_state()[0] - q_home).max())
        observe = _per_second(world.observe, controls)

        seeds = iter(range(1, 10 * repeats))
        scene_load = _median_s(lambda: world.reset(seed=next(seeds)), repeats)
        obj, part = world.scene.part("drawer1")
        cams = world.views_of(obj.name, part.handle_link)
        render = _median_s(lambda: world.render(cams[0]), repeats)
        cloud = _median_s(lambda: world.point_cloud(obj.name, part.handle_link, cams), repeats)
        big = world.views_of(obj.name, part.handle_link, width=640, height=480)[0]
        render_big = _median_s(lambda: world.render(big), max(1, repeats // 3))
    finally:
        world.close()
    return {
        "physics_hz": world.config.physics_hz,
        "control_hz": world.config.control_hz,
        "physics_steps_per_s": physics,
        "control_steps_per_s": control,
        "control_realtime_factor": control / world.config.control_hz,
        "observe_per_s": observe,
        "hold_drift_rad": drift,
        "world_create_s": create_s,
        "scene_load_s": scene_load,
        "camera_160x120_s": render,
        "point_cloud_2_views_s": cloud,
        "camera_640x480_s": render_big,
    }


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
