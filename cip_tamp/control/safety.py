"""The safety envelope σ: robot-specific, task-general limits on what the controllers command.

Order in one physics step: stiffness caps (on the held target), then joint-limit and speed handling
in joint acceleration space, then the torque and torque-rate limits, met by scaling (see
:meth:`SafetyEnvelope._limit`): σ's own torque has priority over the task's. With ``d``
a joint's distance to its nearer limit, judged after braking (``d − q̇²·M_jj/τ_max``, the distance
left when braking at half its torque, so a fast joint is caught while it can still stop):

* ``d < σ1``: the task's joint acceleration on that joint is kept unless it points further towards
  the limit. Then a null-space acceleration cancels that component, which keeps the task's TCP
  acceleration whole (the 7th DoF does the work); only if the null space barely reaches the joint
  is the component removed outright (which bends the task). Why acceleration, not torque: M couples
  the joints, so zeroing a torque does not stop the joint. Removing the component outright, even
  where the null space could carry it, let the TCP drift 16-37 mm in the null-space test. A null-space term then pushes the joint back towards ``σ1``: a joint
  acceleration with J·q̈ = 0, so it does not move the TCP, and where the null space reaches the
  joint it recovers without disturbing the task.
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
    nullspace_reach: float = 0.05  # (I − J⁺J)_jj below this: the null space cannot move joint j

    def __post_init__(self) -> None:
        require(all(k > 0 for k in self.max_stiffness), "max_stiffness", "expected positive numbers")
        require(self.torque_rate_limit > 0, "torque_rate_limit", "expected a positive number (Nm/s)")
        require(self.sigma2 > 0, "sigma2", "expected a positive distance in rad")
        require(self.sigma1 > self.sigma2, "sigma1", f"expected sigma1 > sigma2 ({self.sigma2})")
        require(0 < self.nullspace_reach < 1, "nullspace_reach", "expected a number in (0, 1)")
        for name in ("nullspace_stiffness", "restoring_stiffness"):
            require(getattr(self, name) > 0, name, "expected a positive number")


@dataclass
class SafetyCounters:
    """How often each intervention acted (physics steps; the stiffness cap counts control steps)."""

    stiffness_capped: int = 0
    task_rerouted: int = 0  # past σ1, the task's push towards the limit moved into the null space
    task_blocked: int = 0  # past σ1, the task's push towards the limit removed (null space too weak)
    nullspace: int = 0  # past σ1, null-space recovery active
    restoring: int = 0  # past σ2 (until back past σ1), restoring torque active
    task_scaled: int = 0  # the task's torque shortened to fit the torque and rate limits
    safety_scaled: int = 0  # σ's own recovery torque shortened to fit the torque limits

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
            tau = self._limit(*self._keep_off_limits(dyn, command))
        self._last = tau
        return tau

    def _keep_off_limits(self, dyn: ArmDynamics, command: ControlTorque
                         ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """(compensation, σ's own torque or None when it adds none, what is left of the task's)."""
        cfg, q, dq = self.config, dyn.q, dyn.dq
        to_lower, to_upper = q - self.lower, self.upper - q
        dist = np.minimum(to_lower, to_upper)
        away = np.where(to_lower < to_upper, 1.0, -1.0)
        # Judge the zones on the distance left after braking at half the joint's torque, so a fast
        # joint is caught while it can still stop.
        closing = np.maximum(-away * dq, 0.0)
        braking = closing**2 * np.diag(dyn.M) / self.torque_limit
        judged = dist - braking
        near = judged < cfg.sigma1
        self._latched = (self._latched | (judged < cfg.sigma2)) & near
        if not near.any():
            return command.bias, None, command.task
        acc_task = dyn.Minv @ command.task
        acc_task = self._reroute(acc_task, near & (away * acc_task < 0.0), command)
        acc_task[self._latched] = 0.0
        push = np.where(near, away * cfg.nullspace_stiffness * (cfg.sigma1 - dist)
                        - 2.0 * np.sqrt(cfg.nullspace_stiffness) * dq, 0.0)
        acc_safe = command.nullspace_acceleration(push)
        self.counters.nullspace += 1
        if self._latched.any():
            k = cfg.restoring_stiffness
            restore = away * k * (cfg.sigma1 - dist) - 2.0 * np.sqrt(k) * dq
            acc_safe[self._latched] = restore[self._latched]
            self.counters.restoring += 1
        return command.bias, dyn.M @ acc_safe, dyn.M @ acc_task

    def _reroute(self, acc: np.ndarray, towards: np.ndarray, command: ControlTorque) -> np.ndarray:
        """Stop the task's acceleration of the ``towards`` joints, through the null space if it can.

        Adding a null-space acceleration leaves the task's TCP acceleration as it was, so the task
        is kept whole; only a joint the null space barely reaches (e.g. a wrist roll) has its
        component removed outright, which does bend the task.
        """
        for j in np.flatnonzero(towards):
            unit = np.zeros_like(acc)
            unit[j] = 1.0
            column = command.nullspace_acceleration(unit)
            if column[j] > self.config.nullspace_reach:
                acc = acc - column * (acc[j] / column[j])
                self.counters.task_rerouted += 1
            else:
                acc[j] = 0.0
                self.counters.task_blocked += 1
        return acc

    def _limit(self, bias: np.ndarray, safe: np.ndarray | None, task: np.ndarray) -> np.ndarray:
        """Fit the limits by *scaling*, never clipping, what σ and the task add to compensation.

        σ's torque is scaled (β) first, then the task's (α) into the room left. Scaling keeps each
        one's joint accelerations in proportion (and a null-space torque in the null space);
        clipping one joint of ``M·acc`` does not -- it turned a wrist's braking into a push past σ2.
        A restoring torque (σ2) may break the rate limit, never the torque limit: the shoulder
        torques it must drop to stop a wrist joint otherwise fell 4 Nm per step while the wrist ran on.
        """
        step = self.max_torque_step
        lo = np.maximum(-self.torque_limit, self._last - step)
        hi = np.minimum(self.torque_limit, self._last + step)
        base = bias
        if safe is not None:
            urgent = bool(self._latched.any())
            beta = _largest_scale(bias, safe, -self.torque_limit if urgent else lo, self.torque_limit if urgent else hi)
            self.counters.safety_scaled += int(beta < 1.0)
            base = bias + beta * safe
        alpha = _largest_scale(base, task, lo, hi)
        self.counters.task_scaled += int(alpha < 1.0)
        tau = base + alpha * task
        return np.minimum(np.maximum(tau, -self.torque_limit), self.torque_limit)  # bias alone too big


def _largest_scale(base: np.ndarray, extra: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """The largest s ∈ [0, 1] with lo ≤ base + s·extra ≤ hi wherever base itself is inside.

    Plain floats: for 7 joints a Python loop costs a third of the equivalent numpy expression.
    """
    s = 1.0
    for b, e, low, high in zip(base.tolist(), extra.tolist(), lo.tolist(), hi.tolist()):
        if e > 0.0 and b + s * e > high:
            s = max(0.0, (high - b) / e)
        elif e < 0.0 and b + s * e < low:
            s = max(0.0, (low - b) / e)
    return s
