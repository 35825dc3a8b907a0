"""A fixed-size replay buffer of numpy arrays, sampled with the caller's generator.

Why the caller's generator: the trainer owns every random stream, so a checkpoint holds one RNG state
and a resumed run draws the same batches. ``state``/``load_state`` give plain arrays (no pickles).
A transition may span several env steps (:mod:`cip_tamp.learning.nstep`): ``steps`` says how many, so
the critic bootstraps with γ^steps.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

FIELDS = ("obs", "action", "reward", "next_obs", "done", "steps")


class Batch(NamedTuple):
    obs: np.ndarray
    action: np.ndarray
    reward: np.ndarray  # the discounted sum of the rewards over ``steps`` env steps
    next_obs: np.ndarray  # the observation ``steps`` env steps later
    done: np.ndarray  # 1.0 where the episode terminated (not truncated): no bootstrapping
    steps: np.ndarray | None = None  # env steps spanned (None: one each)


class ReplayBuffer:
    def __init__(self, obs_dim: int, action_dim: int, capacity: int) -> None:
        self.capacity, self.size, self.pos = capacity, 0, 0
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.action = np.zeros((capacity, action_dim), np.float32)
        self.reward = np.zeros((capacity, 1), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.done = np.zeros((capacity, 1), np.float32)
        self.steps = np.ones((capacity, 1), np.float32)

    def __len__(self) -> int:
        return self.size

    def add(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray, done: bool,
            steps: int = 1) -> None:
        i = self.pos
        self.obs[i], self.action[i], self.reward[i], self.next_obs[i] = obs, action, reward, next_obs
        self.done[i], self.steps[i] = done, steps
        self.pos = (self.pos + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> Batch:
        idx = rng.integers(0, self.size, size=batch_size)
        return Batch(*(getattr(self, f)[idx] for f in FIELDS))

    def state(self) -> dict[str, np.ndarray]:
        """The filled part and the write position, for a checkpoint."""
        out = {f: getattr(self, f)[: self.size].copy() for f in FIELDS}
        out["pos"] = np.array([self.pos], np.int64)
        return out

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        n = len(state["obs"])
        for f in FIELDS:
            if f in state:  # checkpoints from before n-step transitions have no "steps": one each
                getattr(self, f)[:n] = state[f]
        self.size, self.pos = n, int(state["pos"][0])
