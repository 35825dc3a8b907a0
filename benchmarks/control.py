"""Control figures: the full control loop in the door domain, one OSC evaluation, and robosuite.

``control_steps_per_s``: 20 Hz policy steps per wall second of the whole loop -- decode the 13-D
action, then per physics substep (12 at 240 Hz) joint read, pinocchio dynamics, OSC, σ, torque
command and physics, then every non-camera sensor (proprioception, tactile, object joints). The
actions are seeded random ones at a third of full scale (a policy's typical size), with σ on, read
in world axes; the ``_tcp`` figures read the same actions in the hand's axes, as trained skills do
now (the OSC then rotates error and twist into the stiffness axes at every substep).
``robosuite_steps_per_s``: robosuite's Door (Panda, OSC_POSE, 20 Hz, no rendering) ``env.step``s
per second -- the same unit and protocol (best of 3 timed runs after a warm-up) -- measured in the
same run when robosuite is installed (see ``benchmarks/README.md``), else null with the reason.
"""

from __future__ import annotations

import dataclasses
import time
import timeit

import numpy as np

from cip_tamp.cli.bench import import_failure
from cip_tamp.control import ActionConfig, ControlLoop, decode_action
from cip_tamp.control.osc import OSCLaw
from cip_tamp.world import World


def _tcp(loop: ControlLoop) -> ActionConfig:
    return dataclasses.replace(loop.config.action, frame="tcp")


def _loop_rate(steps: int, repeats: int, tcp: bool = False) -> tuple[float, int]:
    """(best policy steps per second, physics substeps per policy step)."""
    with World.from_domain("door", seed=0) as world:
        loop = ControlLoop(world)
        reading = _tcp(loop) if tcp else None
        actions = np.random.default_rng(0).uniform(-1 / 3, 1 / 3, (steps, 13))
        best = 0.0
        for _ in range(repeats):
            world.reset()
            loop.reset()
            start = time.perf_counter()
            for a in actions:
                loop.step(a, reading=reading)
                world.observe()
            best = max(best, steps / (time.perf_counter() - start))
        return best, world.config.substeps


def _osc_us(n: int, tcp: bool = False) -> float:
    with World.from_domain("door", seed=0) as world:
        loop = ControlLoop(world)
        q, _ = world.arm_state()
        dyn = loop.dynamics.at(q, np.full(7, 0.1))
        reading = _tcp(loop) if tcp else loop.config.action
        law = OSCLaw(loop.config.osc, decode_action(np.full(13, 0.3), dyn.X_WT, reading))  # as the loop holds it
        return min(timeit.repeat(lambda: law(dyn), number=n, repeat=5)) / n * 1e6


def _robosuite_rate(steps: int, repeats: int) -> tuple[float | None, str | None]:
    """Best of ``repeats`` timed runs of ``steps`` env steps, as for our loop (same protocol both sides)."""
    try:
        import robosuite
        from robosuite.controllers import load_composite_controller_config
    except ImportError as err:
        return None, (f"{import_failure('robosuite', err)}; see benchmarks/README.md "
                      "(pip install -e '.[bench]', then pip install --no-deps robosuite==1.5.2)")
    try:
        env = robosuite.make(
            "Door", robots="Panda", controller_configs=load_composite_controller_config(controller="BASIC",
                                                                                      robot="Panda"),
            has_renderer=False, has_offscreen_renderer=False, use_camera_obs=False, control_freq=20,
            horizon=10 * steps * repeats,
        )
    except Exception as err:  # noqa: BLE001 -- many failure modes (mujoco version, assets): report them
        return None, f"robosuite could not build Door: {type(err).__name__}: {err}"
    try:
        env.reset()
        low, high = env.action_spec
        rng = np.random.default_rng(0)
        for _ in range(10):  # warm-up (numba compiles on first use)
            env.step(rng.uniform(low, high) / 3)
        best = 0.0
        for _ in range(repeats):
            start = time.perf_counter()
            for _ in range(steps):
                env.step(rng.uniform(low, high) / 3)
            best = max(best, steps / (time.perf_counter() - start))
        return best, None
    finally:
        env.close()


def run(quick: bool = False) -> dict:
    steps, repeats = (100, 2) if quick else (600, 3)
    ours, substeps = _loop_rate(steps, repeats)
    ours_tcp, _ = _loop_rate(steps, repeats, tcp=True)
    theirs, reason = _robosuite_rate(steps, repeats)
    n = 2000 if quick else 20000
    return {
        "control_steps_per_s": round(ours, 1),
        "control_steps_per_s_tcp": round(ours_tcp, 1),
        "physics_substeps_per_s": round(ours * substeps),
        "osc_us": round(_osc_us(n), 2),
        "osc_us_tcp": round(_osc_us(n, tcp=True), 2),
        "robosuite_steps_per_s": None if theirs is None else round(theirs, 1),
        "robosuite_reason": reason,
        "ratio_vs_robosuite": None if theirs is None else round(ours / theirs, 2),
    }


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
