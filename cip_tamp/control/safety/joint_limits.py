"""σ's joint-limit guard: the σ1/σ2 zones, worked in joint-acceleration space.

Why acceleration, not torque: M couples the joints, so zeroing one joint's torque does not stop it. With
``d`` a joint's distance to its nearer limit, the zones are judged on the distance left after braking
(``d − q̇²·maxᵢ|M_ij|/τ_max,i``: braking joint j alone takes ``M[:, j]·q̈_j``, so whichever joint's torque
limit that column meets first -- a weak wrist under an elbow -- sets how fast j can stop), so a fast joint
is caught while it can still stop:

* inside σ1: the task's acceleration of that joint is kept unless it points further towards the limit;
  then a null-space acceleration cancels that component, which keeps the task's TCP acceleration whole
  (the 7th DoF does the work); only where the null space barely reaches the joint is the component removed
  outright (which bends the task). A null-space push (J·q̈ = 0) moves the joint back towards σ1 without
  moving the TCP.
* inside σ2: a restoring PD overrides the joint's acceleration (it does move the TCP) and stays latched
  until the joint is back past σ1 (hysteresis, so it does not chatter at σ2). While a latched joint still
  closes in, the task yields, in proportion to that speed (all of it at ``yield_speed``), to braking of
  the other joints: holding a handle the arm is a closed chain, and the task's torque on the other joints
  reaches the latched one through the grasp. Braking rather than zero torque, because a free arm coasts;
  once the restoring torque wins the task has its torque back, because withholding it until σ1 stalls
  doors whose opening passes a wrist near σ2.

The springs act on ``max(σ1 − d, 0)``, so they never pull a joint towards its limit: a fast joint may be
judged near while still farther than σ1, and there only the damping acts, which brakes it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cip_tamp.control.dynamics import ArmDynamics, ControlTorque, NullSpace
from cip_tamp.control.safety.config import SafetyConfig
from cip_tamp.robot import RobotSpec


class Guarded(NamedTuple):
    """What the guard made of a step with some joint inside σ1: its own torque and the task's, both to go
    on top of compensation, and what it did (per-joint reroutes and blocks; ``restoring``: a joint is
    latched inside σ2, so its torque is urgent)."""

    safe: np.ndarray
    task: np.ndarray
    rerouted: int
    blocked: int
    restoring: bool


class JointLimitGuard:
    """The zones for one robot, with the one piece of state they need: which joints are latched."""

    def __init__(self, spec: RobotSpec, config: SafetyConfig) -> None:
        self.config = config
        self._lower, self._upper = [float(x) for x in spec.limits.lower], [float(x) for x in spec.limits.upper]
        self._per_torque = (1.0 / np.array(spec.limits.torque))[:, None]
        self._latched = [False] * spec.dof

    def reset(self) -> None:
        self._latched = [False] * len(self._latched)

    def guard(self, dyn: ArmDynamics, command: ControlTorque) -> Guarded | None:
        """σ's and the task's torque while some joint is judged inside σ1; None (task untouched) otherwise."""
        dist, away, near = self._judge(dyn)
        if not any(near):
            return None
        return self._keep_off_limits(dyn, command, np.array(dist), np.array(away), np.array(near))

    def _judge(self, dyn: ArmDynamics) -> tuple[list[float], list[float], list[bool]]:
        """Per joint the distance to the nearer limit, the direction away from it and whether it is judged
        inside σ1, latches updated. One pass in plain floats: it runs every physics step, and for 7 joints
        a Python loop costs a fraction of the numpy calls it replaces."""
        sigma1, sigma2 = self.config.sigma1, self.config.sigma2
        dist, away, near, latched = [], [], [], []
        stopping = np.max(np.abs(dyn.M) * self._per_torque, axis=0).tolist()
        for q, dq, c, lower, upper, was in zip(dyn.q.tolist(), dyn.dq.tolist(), stopping, self._lower,
                                               self._upper, self._latched):
            to_lower, to_upper = q - lower, upper - q
            if to_lower < to_upper:
                a, d = 1.0, to_lower
            else:
                a, d = -1.0, to_upper
            closing = -a * dq
            if closing < 0.0:  # noqa: PLR1730 -- max(): a builtin call per joint per step, measurably slower
                closing = 0.0
            judged = d - closing * closing * c  # the distance left after braking at half the torque allowed
            is_near = judged < sigma1
            dist.append(d)
            away.append(a)
            near.append(is_near)
            latched.append((was or judged < sigma2) and is_near)
        self._latched = latched
        return dist, away, near

    def _keep_off_limits(self, dyn: ArmDynamics, command: ControlTorque, dist: np.ndarray, away: np.ndarray,
                         near: np.ndarray) -> Guarded:
        cfg, dq = self.config, dyn.dq
        latched = np.array(self._latched)
        restoring = bool(latched.any())
        nullspace = NullSpace(command.J)
        acc_task = np.dot(dyn.Minv, command.task)
        acc_task, rerouted, blocked = self._reroute(acc_task, near & (away * acc_task < 0.0), nullspace)
        k = cfg.restoring_stiffness
        damping = 2.0 * np.sqrt(k)  # the restoring PD's, critical
        if restoring:  # σ2: the task yields to braking as far as a latched joint still closes in
            closing = float(np.max(-away[latched] * dq[latched]))
            keep = min(1.0, max(0.0, 1.0 - closing / cfg.yield_speed))
            acc_task = keep * acc_task + (1.0 - keep) * (-damping * dq)
            acc_task[latched] = 0.0
        inside = np.maximum(cfg.sigma1 - dist, 0.0)  # springs only ever push away from a limit
        push = np.where(near, away * cfg.nullspace_stiffness * inside - 2.0 * np.sqrt(cfg.nullspace_stiffness) * dq,
                        0.0)
        acc_safe = nullspace.project(push)
        if restoring:
            restore = away * k * inside - damping * dq
            acc_safe[latched] = restore[latched]
        return Guarded(np.dot(dyn.M, acc_safe), np.dot(dyn.M, acc_task), rerouted, blocked, restoring)

    def _reroute(self, acc: np.ndarray, towards: np.ndarray, nullspace: NullSpace) -> tuple[np.ndarray, int, int]:
        """Stop the task's acceleration of the ``towards`` joints, through the null space if it can; with
        how many joints were rerouted and how many blocked.

        Adding a null-space acceleration leaves the task's TCP acceleration as it was, so the task
        keeps its motion; a joint the null space barely reaches (e.g. a wrist roll) has its component
        removed outright, which does bend the task.
        """
        rerouted = blocked = 0
        for j in np.flatnonzero(towards):
            unit = np.zeros_like(acc)
            unit[j] = 1.0
            column = nullspace.project(unit)
            if column[j] > self.config.nullspace_reach:
                acc = acc - column * (acc[j] / column[j])
                rerouted += 1
            else:
                acc[j] = 0.0
                blocked += 1
        return acc, rerouted, blocked
