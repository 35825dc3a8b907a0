"""World figures: physics and control throughput in the kitchen, scene load time, camera timing, and
what recording a run costs.

One control step = ``physics_hz / control_hz`` physics steps with the arm held by gravity compensation
plus joint PD (recomputed with pinocchio every physics step) and then every sensor but the cameras.
``record_ratio``: wall time of the kitchen's ``(open drawer1)`` run with ``--record`` (GIF written) over
the same run without, the worst of seeds 0-2; per seed also the ratio of CPU times (steadier on a busy
machine). Quick mode skips these runs (seconds each).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from cip_tamp.paths import data_dir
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


def _run_s(seed: int, record: bool) -> tuple[float, float, bool]:
    """Wall and CPU seconds to execute the kitchen goal (and write its outputs), and whether it was reached."""
    from cip_tamp.tamp.goals import parse_goal
    from cip_tamp.tamp.library import SkillLibrary
    from cip_tamp.tamp.session import RunRequest, execute_goal

    library = SkillLibrary.load(data_dir("skills"))  # the shipped skills, never a user's
    with tempfile.TemporaryDirectory() as out:
        request = RunRequest("kitchen", "(open drawer1)", parse_goal("(open drawer1)"), seed, out=Path(out),
                             record=record)
        start, cpu = time.perf_counter(), time.process_time()
        report = execute_goal(request, library=library)
        return time.perf_counter() - start, time.process_time() - cpu, bool(report.success)


def record_figures(seeds: list[int]) -> dict:
    ratios = {}
    for seed in seeds:
        plain, plain_cpu, ok = _run_s(seed, record=False)
        recorded, recorded_cpu, ok_recorded = _run_s(seed, record=True)
        ratios[f"seed_{seed}"] = {"run_s": round(plain, 2), "recorded_s": round(recorded, 2),
                                  "ratio": round(recorded / plain, 2), "cpu_ratio": round(recorded_cpu / plain_cpu, 2),
                                  "reached": ok and ok_recorded}
    worst = max((r["ratio"] for r in ratios.values()), default=None)
    return {"record_ratio": worst, "record_runs": ratios}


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
        **(record_figures([]) if quick else record_figures([0, 1, 2])),
    }


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
