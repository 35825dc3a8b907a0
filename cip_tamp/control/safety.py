"""The safety envelope σ: robot-specific, task-general limits on what the controllers command.

Order in one physics step: stiffness caps (on the held target), then joint-limit handling in joint
acceleration space, then the torque-rate limit, then clipping to the torque limits (last, so the
limits always hold). With ``d`` a joint's distance to its nearer limit:

* ``d < σ1``: the task's joint acceleration on that joint is kept unless it points further towards
  the limit, in which case that one component is removed. Why acceleration, not torque: M couples
  the joints, so zeroing a torque does not stop the joint; removing the acceleration does, and leaves
  every other joint's share of the task as it was (the TCP follows the task in every direction that
  joint is not needed for). A null-space term then pushes the joint back towards ``σ1``; through Nᵀ it
  does not move the TCP, so where the null space reaches the joint it recovers without disturbing
  the task.
* ``d < σ2``: a direct restoring PD on that joint overrides its acceleration (it does move the TCP)
  and stays on until the joint is back past ``σ1`` (hysteresis, so it does not chatter at σ2).

Every intervention is counted in :class:`SafetyCounters` (per physics step in which it acted).
``enabled: false`` (the paper's "no safety" ablation) passes the controller's torque through.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from cip_tamp.control.action import OSCTarget
from cip_tamp.control.dynamics import ArmDynamics, ControlTorque
from cip_tamp.robot import RobotSpec
from cip_tamp.schema import require


@dataclass(frozen=True)
class SafetyConfig:
    """σ for one robot (``domains/robots/control/<robot>.yaml``); torque limits come from the RobotSpec."""

    enabled: bool = True
    max_stiffness: tuple[float, float] = (300.0, 300.0)  # position, rotation (1/s²)
    torque_rate_limit: float = 1000.0  # Nm/s (Franka's datasheet dτ/dt limit)
    sigma1: float = 0.3  # rad from a limit: null-space recovery
    sigma2: float = 0.2  # rad from a limit: direct restoring torque
    nullspace_stiffness: float = 100.0  # 1/s²
    restoring_stiffness: float = 400.0  # 1/s²

    def __post_init__(self) -> None:
        require(all(k > 0 for k in self.max_stiffness), "max_stiffness", "expected positive numbers")
        require(self.torque_rate_limit > 0, "torque_rate_limit", "expected a positive number (Nm/s)")
        require(self.sigma2 > 0, "sigma2", "expected a positive distance in rad")
        require(self.sigma1 > self.sigma2, "sigma1", f"expected sigma1 > sigma2 ({self.sigma2})")
        for name in ("nullspace_stiffness", "restoring_stiffness"):
            require(getattr(self, name) > 0, name, "expected a positive number")


@dataclass
class SafetyCounters:
    """How often each intervention acted (physics steps; the stiffness cap counts control steps)."""

    stiffness_capped: int = 0
    task_blocked: int = 0  # past σ1, the task's push towards the limit removed
    nullspace: int = 0  # past σ1, null-space recovery active
    restoring: int = 0  # past σ2 (until back past σ1), restoring torque active
    torque_rate_limited: int = 0
    torque_clipped: int = 0

    @property
    def total(self) -> int:
        return sum(getattr(self, f.name) for f in fields(self))


class SafetyEnvelope:
    """σ with its state (last torque, latched joints) and counters; ``dt`` is the physics step."""

    def __init__(self, spec: RobotSpec, config: SafetyConfig, dt: float) -> None:
        self.config = config
        self.lower = np.array(spec.limits.lower)
        self.upper = np.array(spec.limits.upper)
        self.torque_limit = np.array(spec.limits.torque)
        self.max_torque_step = config.torque_rate_limit * dt
        self.counters = SafetyCounters()
        self._last = np.zeros(spec.dof)
        self._latched = np.zeros(spec.dof, dtype=bool)

    def reset(self, torque: np.ndarray) -> None:
        """Start a new episode from ``torque`` (e.g. gravity at rest), so the rate limit does not sag."""
        self._last = np.asarray(torque, dtype=float).copy()
        self._latched[:] = False
        self.counters = SafetyCounters()

    def cap_target(self, target: OSCTarget) -> OSCTarget:
        """Apply the stiffness caps to a new target (once per control step)."""
        if not self.config.enabled:
            return target
        cap = np.repeat(self.config.max_stiffness, 3)
        if np.any(target.stiffness > cap):
            self.counters.stiffness_capped += 1
            return target._replace(stiffness=np.minimum(target.stiffness, cap))
        return target

    def filter(self, dyn: ArmDynamics, command: ControlTorque) -> np.ndarray:
        """The torque to send this physics step."""
        if not self.config.enabled:
            tau = command.total
        else:
            tau = self._limit(self._keep_off_limits(dyn, command))
        self._last = tau
        return tau

    def _keep_off_limits(self, dyn: ArmDynamics, command: ControlTorque) -> np.ndarray:
        cfg, q, dq = self.config, dyn.q, dyn.dq
        to_lower, to_upper = q - self.lower, self.upper - q
        dist = np.minimum(to_lower, to_upper)
        away = np.where(to_lower < to_upper, 1.0, -1.0)
        near = dist < cfg.sigma1
        self._latched = (self._latched | (dist < cfg.sigma2)) & near
        if not near.any():
            return command.total
        acc = dyn.Minv @ command.task
        blocked = near & (away * acc < 0.0)
        acc[blocked] = 0.0
        self.counters.task_blocked += int(blocked.any())
        push = np.where(near, away * cfg.nullspace_stiffness * (cfg.sigma1 - dist)
                        - 2.0 * np.sqrt(cfg.nullspace_stiffness) * dq, 0.0)
        acc += dyn.Minv @ command.nullspace(dyn.M @ push, dyn.Minv)
        self.counters.nullspace += 1
        if self._latched.any():
            k = cfg.restoring_stiffness
            restore = away * k * (cfg.sigma1 - dist) - 2.0 * np.sqrt(k) * dq
            acc[self._latched] = restore[self._latched]
            self.counters.restoring += 1
        return dyn.M @ acc + command.bias

    def _limit(self, tau: np.ndarray) -> np.ndarray:
        # np.minimum/np.maximum: np.clip's Python wrapper costs ~10 µs per call at the physics rate
        step = self.max_torque_step
        limited = np.minimum(np.maximum(tau, self._last - step), self._last + step)
        self.counters.torque_rate_limited += int((limited != tau).any())
        clipped = np.minimum(np.maximum(limited, -self.torque_limit), self.torque_limit)
        self.counters.torque_clipped += int((clipped != limited).any())
        return clipped

