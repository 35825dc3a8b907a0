"""n-step transitions: an episode's steps summed ``n`` at a time before they enter a replay buffer.

Why: contact episodes here are short (B ends most door episodes after ~20 steps) and the reward for
keeping hold of a turning handle arrives steps after the action that kept it. With one-step targets
the critic needs one update per step of that delay to pass it back; summing n rewards passes it n
steps per update (as in Rainbow, D4PG and DrQ-v2). The cost is bias: the n − 1 later actions were the
behaviour policy's, not the current one's, so a long window rates an action by what that policy did
next. ``short`` > 0 writes each step's ``short``-step transition beside its n-step one, and the critic,
sampling both, regresses to their average -- a two-term λ-return, tried on the doors with 10 and 5
steps (``docs/learning.md``): 10 alone learned the swing sooner but left some runs stuck at the catch.

Each transition (s_t, a_t, Σ_{k<m} γ^k r_{t+k}, s_{t+m}, done, m) has m = n, or fewer at the episode's
end: a terminal step ends every open window without bootstrapping, a truncation (the horizon)
bootstraps the shorter windows from the last observation. The short transition is written only when
the window holds more than ``short`` steps; it bootstraps from the observation ``short`` steps on.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from cip_tamp.learning.replay import ReplayBuffer
from cip_tamp.schema import require


class NStepWriter:
    """Feeds ``buffer`` n-step transitions; call :meth:`add` per env step and :meth:`end_episode` after."""

    def __init__(self, buffer: ReplayBuffer, n: int, gamma: float, short: int = 0) -> None:
        require(n >= 1, "n_step", "expected at least 1 env step per transition")
        require(short >= 0, "short_step", "expected 0 (none) or a positive number of env steps")
        self.buffer, self.n, self.gamma, self.short = buffer, n, gamma, short
        self._window: deque[tuple[np.ndarray, np.ndarray, float]] = deque()
        self._last_obs: np.ndarray | None = None

    def add(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
            terminated: bool) -> None:
        self._window.append((obs, action, reward))
        self._last_obs = next_obs
        if terminated:
            self._flush(done=True)
        elif len(self._window) == self.n:
            self._emit(done=False)

    def end_episode(self) -> None:
        """Write the windows still open (a truncated episode's last n − 1 steps), bootstrapping."""
        self._flush(done=False)

    def _flush(self, done: bool) -> None:
        while self._window:
            self._emit(done)

    def _emit(self, done: bool) -> None:
        obs, action, _ = self._window[0]
        if 0 < self.short < len(self._window):
            self.buffer.add(obs, action, self._discounted(self.short), self._window[self.short][0], False, self.short)
        self.buffer.add(obs, action, self._discounted(len(self._window)), self._last_obs, done, len(self._window))
        self._window.popleft()

    def _discounted(self, steps: int) -> float:
        return sum(self.gamma ** k * r for k, (_, _, r) in zip(range(steps), self._window))
