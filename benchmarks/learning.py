"""Learning-layer throughput: env resets and steps per second, TD3 updates per second (with and without
the BC + Q-filter term, and without the critics' layer norm for its cost), on this machine with one torch
thread.

Run: ``cip-tamp bench learning`` (``--quick`` for a smoke run).
"""

from __future__ import annotations

import time

import numpy as np
import torch

from cip_tamp.action_config import GRIPPER
from cip_tamp.learning import ACTION_NAMES, OBSERVATION_NAMES, TD3, CipEnv, ReplayBuffer, TD3Config


def _env_figures(task: str, ablation: str, episodes: int) -> dict:
    env = CipEnv(task, ablation)
    rng = np.random.default_rng(0)
    reset_s, step_s, steps = 0.0, 0.0, 0
    try:
        env.reset(seed=episodes)  # the first reset builds the planning scene's self-collision table (cached)
        for ep in range(episodes):
            t0 = time.perf_counter()
            env.reset(seed=ep)
            reset_s += time.perf_counter() - t0
            t0 = time.perf_counter()
            for _ in range(env.horizon):
                a = rng.uniform(-1, 1, len(ACTION_NAMES)) * 0.2
                a[GRIPPER] = 1.0  # keep holding: longer episodes
                _, _, terminated, truncated, _ = env.step(a)
                steps += 1
                if terminated or truncated:
                    break
            step_s += time.perf_counter() - t0
    finally:
        env.close()
    return {"reset_s": reset_s / episodes, "env_steps_per_s": steps / step_s, "steps": steps}


def _update_rate(n: int, demos: bool, layer_norm: bool = True) -> float:
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    obs_dim, act_dim = len(OBSERVATION_NAMES), len(ACTION_NAMES)
    buf = ReplayBuffer(obs_dim, act_dim, 5000)
    for _ in range(5000):
        buf.add(rng.normal(size=obs_dim), rng.uniform(-1, 1, act_dim), rng.normal(), rng.normal(size=obs_dim), False)
    agent = TD3(obs_dim, act_dim, TD3Config(critic_layer_norm=layer_norm))
    agent.update(buf.sample(rng, 256), buf.sample(rng, 64) if demos else None)
    t0 = time.perf_counter()
    for _ in range(n):
        agent.update(buf.sample(rng, 256), buf.sample(rng, 64) if demos else None)
    return n / (time.perf_counter() - t0)


def run(quick: bool = False) -> dict:
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        episodes, updates = (2, 50) if quick else (10, 500)
        return {
            "door_cip_env": _env_figures("door", "cip", episodes),
            "door_e2e_env": _env_figures("door", "e2e", episodes),
            "td3_updates_per_s": _update_rate(updates, demos=False),
            "td3_bc_qfilter_updates_per_s": _update_rate(updates, demos=True),
            "td3_updates_per_s_plain_critic": _update_rate(updates, demos=False, layer_norm=False),
        }
    finally:
        torch.set_num_threads(threads)
