"""σ's torque budget: the torque and torque-rate limits, met by *scaling* what is added to compensation.

σ's own torque is scaled (β) first, then the task's (α) into the room left. Scaling keeps each one's
joint accelerations in proportion (and a null-space torque in the null space); clipping one joint of
``M·q̈`` does not -- it turned a wrist's braking into a push past σ2. A restoring torque (σ2) may break
the rate limit, never the torque limit: rate-limited shoulder torques otherwise kept driving a wrist by
coupling while it ran on. Only compensation itself can exceed the torque limit; it is clipped last.

Plain floats throughout: for 7 joints a Python loop costs less than the numpy calls it replaces, with
the same IEEE operations in the same order, so the same numbers (docs/control.md, "Speed").
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np


class Fitted(NamedTuple):
    """The torque to send and whether σ's own part (β < 1) or the task's (α < 1) was shortened."""

    torque: np.ndarray
    safety_scaled: bool
    task_scaled: bool


class TorqueBudget:
    """The limits, and the last torque sent (the rate limit is about the step from it)."""

    def __init__(self, torque_limit: tuple[float, ...], rate_limit: float, dt: float) -> None:
        self._limit = [float(t) for t in torque_limit]
        self._step = rate_limit * dt  # the largest change of a joint's torque in one physics step
        self._last = np.zeros(len(self._limit))

    def reset(self, torque: np.ndarray) -> None:
        """Start from ``torque`` (e.g. gravity at rest), so the rate limit does not sag at the start."""
        self._last = np.asarray(torque, dtype=float).copy()

    def fit(self, bias: np.ndarray, task: np.ndarray, safe: np.ndarray | None = None, urgent: bool = False
            ) -> Fitted:
        """``bias + β·safe + α·task`` with the largest β, then α, in [0, 1] that fit; ``urgent``: β need only
        fit the torque limit (a restoring torque may break the rate limit)."""
        limit, last = self._limit, self._last.tolist()
        base = bias.tolist()
        beta = 1.0
        if safe is not None:
            extra = safe.tolist()
            beta = largest_scale(base, extra, last, limit, math.inf if urgent else self._step)
            base = [b + beta * e for b, e in zip(base, extra)]
        extra = task.tolist()
        alpha = largest_scale(base, extra, last, limit, self._step)
        tau = [b + alpha * e for b, e in zip(base, extra)]
        for j, t in enumerate(limit):  # np.clip's values, without a builtin call per joint
            if tau[j] < -t:
                tau[j] = -t
            elif tau[j] > t:
                tau[j] = t
        self._last = np.array(tau)
        return Fitted(self._last, beta < 1.0, alpha < 1.0)


def largest_scale(base: list[float], extra: list[float], last: list[float], limit: list[float], step: float
                  ) -> float:
    """The largest s ∈ [0, 1] with base + s·extra within ±limit and within ``step`` of ``last`` (the torque
    and rate limits; ``step`` = ∞: the torque limit alone), wherever base itself is inside."""
    s = 1.0
    for b, e, x, t in zip(base, extra, last, limit):
        if e > 0.0:
            high = x + step
            if t < high:  # noqa: PLR1730 -- min(t, x + step) without the builtin call, as below
                high = t
            if b + s * e > high:
                s = (high - b) / e
                if not s > 0.0:
                    s = 0.0
        elif e < 0.0:
            low = x - step
            if low < -t:  # noqa: PLR1730
                low = -t
            if b + s * e < low:
                s = (low - b) / e
                if not s > 0.0:
                    s = 0.0
    return s
