"""Time parameterisation: a trapezoidal velocity profile per path segment, within joint limits.

Why stop at every waypoint: the planner checked the straight segments between waypoints, and any
blend that cuts a corner leaves that checked polyline. After shortcutting a path has few waypoints,
so the stops cost little, and each segment is exact: every joint stays within its velocity and
acceleration limit, moving in sync with the slowest one.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np


@dataclass(frozen=True)
class _Segment:
    t0: float
    q0: np.ndarray
    delta: np.ndarray
    accel: float  # path acceleration s̈ (1/s²) on s ∈ [0, 1]
    t_acc: float
    t_cruise: float

    @property
    def duration(self) -> float:
        return 2 * self.t_acc + self.t_cruise

    def sample(self, t: float) -> tuple[float, float, float]:
        """Path parameter s, ṡ, s̈ at time ``t`` after the segment's start."""
        a, ta, tc = self.accel, self.t_acc, self.t_cruise
        v = a * ta
        if t < ta:
            return 0.5 * a * t * t, a * t, a
        if t < ta + tc:
            return 0.5 * a * ta * ta + v * (t - ta), v, 0.0
        r = max(self.duration - t, 0.0)
        return 1.0 - 0.5 * a * r * r, a * r, -a


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory: rest at every waypoint, trapezoidal in between."""

    waypoints: np.ndarray
    segments: tuple[_Segment, ...]

    @property
    def duration(self) -> float:
        return self.segments[-1].t0 + self.segments[-1].duration if self.segments else 0.0

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Desired (q, q̇, q̈) at time ``t`` (held at the ends)."""
        if not self.segments or t >= self.duration:
            return self.waypoints[-1].copy(), np.zeros(self.waypoints.shape[1]), np.zeros(self.waypoints.shape[1])
        t = max(t, 0.0)
        seg = next(s for s in reversed(self.segments) if t >= s.t0)
        s, ds, dds = seg.sample(t - seg.t0)
        return seg.q0 + s * seg.delta, ds * seg.delta, dds * seg.delta

    def sampled(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Times and positions every ``dt`` (last sample at the end)."""
        times = np.append(np.arange(0.0, self.duration, dt), self.duration)
        return times, np.array([self.sample(t)[0] for t in times])


def time_parameterize(waypoints: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray) -> Trajectory:
    """Time a polyline so every joint respects ``velocity`` and ``acceleration`` (per-joint limits)."""
    waypoints = np.asarray(waypoints, dtype=float)
    velocity, acceleration = np.asarray(velocity, dtype=float), np.asarray(acceleration, dtype=float)
    segments, t0 = [], 0.0
    for q0, q1 in pairwise(waypoints):
        delta = q1 - q0
        moving = np.abs(delta) > 1e-12
        if not moving.any():
            continue
        v_max = float(np.min(velocity[moving] / np.abs(delta[moving])))
        a_max = float(np.min(acceleration[moving] / np.abs(delta[moving])))
        if v_max * v_max / a_max >= 1.0:  # never reaches cruise: triangular profile
            t_acc, t_cruise = float(np.sqrt(1.0 / a_max)), 0.0
        else:
            t_acc, t_cruise = v_max / a_max, (1.0 - v_max * v_max / a_max) / v_max
        seg = _Segment(t0, q0, delta, a_max, t_acc, t_cruise)
        segments.append(seg)
        t0 += seg.duration
    return Trajectory(waypoints, tuple(segments))
