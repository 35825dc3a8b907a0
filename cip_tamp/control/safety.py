"""The safety envelope σ: robot-specific, task-general limits on what the controllers command.

Order in one physics step: stiffness caps (on the held target), then joint-limit and speed handling
in joint acceleration space, then the torque and torque-rate limits, met by scaling (see
:meth:`SafetyEnvelope._limit`): σ's own torque has priority over the task's. With ``d``
a joint's distance to its nearer limit, judged after braking (``d − q̇²·maxᵢ|M_ij|/τ_max,i``, the
distance left when braking at half the torque of whichever joint braking it loads most -- a 12 Nm
wrist under an elbow -- so a fast joint is caught while it can still stop; such a
joint may still be farther than ``σ1``, and there σ only brakes it -- the springs below act on
``max(σ1 − d, 0)``, so they never pull a joint towards its limit):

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
  While a latched joint still closes in on its limit the task yields, in proportion to that speed
  (all of it at ``yield_speed``), to braking of the other joints (the PD's damping): with the hand
  holding a handle the arm is a closed chain, and the task's torque on the *other* joints reached the
  latched joint through the grasp (measured: a wrist driven from σ2 to B's 5° margin at 2 rad/s
  while its 12 Nm braked). Braking, not zero torque: a free arm coasted (measured: 8 rad/s). Once
  the restoring torque wins, the task has its torque back: withholding it until σ1 stalled doors
  whose opening passes a wrist near σ2 (eval success 0.9 → 0.7).

Once per control step, before Γ: while the hand holds the part π acts on, a release command is read
as "close" (:meth:`SafetyEnvelope.keep_grasp`).

Every intervention is counted in :class:`SafetyCounters` (per physics step in which it acted).
``enabled: false`` (the paper's "no safety" ablation) passes the controller's torque through.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from cip_tamp.control.action import OSCTarget
from cip_tamp.control.dynamics import ArmDynamics, ControlTorque, NullSpace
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
    yield_speed: float = 0.2  # rad/s: a latched joint closing in this fast leaves the task no torque
    nullspace_reach: float = 0.05  # (I − J⁺J)_jj below this: the null space cannot move joint j
    hold_grasp: bool = True  # refuse π's release while the handle is held: letting go is Γ's, after β

    def __post_init__(self) -> None:
        require(all(k > 0 for k in self.max_stiffness), "max_stiffness", "expected positive numbers")
        require(self.torque_rate_limit > 0, "torque_rate_limit", "expected a positive number (Nm/s)")
        require(self.sigma2 > 0, "sigma2", "expected a positive distance in rad")
        require(self.sigma1 > self.sigma2, "sigma1", f"expected sigma1 > sigma2 ({self.sigma2})")
        require(0 < self.nullspace_reach < 1, "nullspace_reach", "expected a number in (0, 1)")
        for name in ("nullspace_stiffness", "restoring_stiffness", "yield_speed"):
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
    release_refused: int = 0  # control steps in which π's gripper entry would have let go of a held handle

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
        self._stiffness_cap = np.repeat(config.max_stiffness, 3)
        self.counters = SafetyCounters()
        self._lower, self._upper = self.lower.tolist(), self.upper.tolist()
        self._torque_limit = self.torque_limit.tolist()
        self._per_torque = (1.0 / self.torque_limit)[:, None]
        self._last = np.zeros(spec.dof)
        self._latched = np.zeros(spec.dof, dtype=bool)
        self._latched_list = [False] * spec.dof

    def reset(self, torque: np.ndarray) -> None:
        """Start a new episode from ``torque`` (e.g. gravity at rest), so the rate limit does not sag."""
        self._last = np.asarray(torque, dtype=float).copy()
        self._latched[:] = False
        self._latched_list = [False] * len(self._latched_list)
        self.counters = SafetyCounters()

    def cap_target(self, target: OSCTarget) -> OSCTarget:
        """Apply the stiffness caps to a new target (once per control step)."""
        if not self.config.enabled:
            return target
        cap = self._stiffness_cap
        if (target.stiffness > cap).any():
            self.counters.stiffness_capped += 1
            return target._replace(stiffness=np.minimum(target.stiffness, cap))
        return target

    def keep_grasp(self, target: OSCTarget, holding: bool) -> OSCTarget:
        """Close the gripper instead of opening it while ``holding`` (once per control step).

        Why in σ: every contact skill fails the moment it lets go (B's contact-lost test), so a release
        during π is never part of a task, only of a policy that has not learned yet -- in two paper-door
        runs that never learned, π's own release ended about half of the episodes that lost the handle."""
        if not (self.config.enabled and self.config.hold_grasp and holding) or target.gripper > 0.0:
            return target
        self.counters.release_refused += 1
        return target._replace(gripper=1.0)

    def filter(self, dyn: ArmDynamics, command: ControlTorque) -> np.ndarray:
        """The torque to send this physics step."""
        if not self.config.enabled:
            tau = command.total
        else:
            dist, away, near, alpha = self._scan(dyn, command)
            if any(near):
                tau = self._limit(*self._keep_off_limits(dyn, command, dist, away, near))
            else:  # the usual case: only the torque and rate limits act, and _scan has scaled the task
                self._latched[:] = False
                self.counters.task_scaled += int(alpha < 1.0)
                tau = [b + alpha * e for b, e in zip(command.bias.tolist(), command.task.tolist())]
                for j, t in enumerate(self._torque_limit):  # np.clip's values, without the builtin calls
                    if tau[j] < -t:
                        tau[j] = -t
                    elif tau[j] > t:
                        tau[j] = t
                tau = np.array(tau)
        self._last = tau
        return tau

    def _scan(self, dyn: ArmDynamics, command: ControlTorque
              ) -> tuple[list[float], list[float], list[bool], float]:
        """One pass over the joints, in plain floats (for 7 joints a Python loop costs a fraction of
        the two dozen numpy calls it replaces, and this runs every physics step): per joint the
        distance to the nearer limit, the direction away from it and whether it is judged inside σ1
        (latches updated), and the task's scale into the torque and rate limits as :meth:`_limit`
        computes it when σ adds nothing (the same operations in the same order as
        :func:`_largest_scale`, so the same number). Inlined, not calls: that is where the time went.
        """
        sigma1, sigma2, step = self.config.sigma1, self.config.sigma2, self.max_torque_step
        dist, away, near, latched = [], [], [], []
        s = 1.0
        # per joint j, max_i |M_ij| / τ_max,i: braking j alone takes M[:, j]·q̈_j, so the joint whose
        # torque limit that column meets first (a 12 Nm wrist under an elbow) sets how fast j can stop
        stopping = np.max(np.abs(dyn.M) * self._per_torque, axis=0).tolist()
        for q, dq, c, lower, upper, t, was, b, e, x in zip(
                dyn.q.tolist(), dyn.dq.tolist(), stopping, self._lower, self._upper,
                self._torque_limit, self._latched_list, command.bias.tolist(), command.task.tolist(),
                self._last.tolist()):
            to_lower, to_upper = q - lower, upper - q
            if to_lower < to_upper:
                a, d = 1.0, to_lower
            else:
                a, d = -1.0, to_upper
            closing = -a * dq
            if closing < 0.0:  # noqa: PLR1730 -- max(): a builtin call per joint per step, measurably slower
                closing = 0.0
            # Judge the zones on the distance left after braking at half the torque ``stopping`` allows,
            # so a fast joint is caught while it can still stop.
            judged = d - closing * closing * c
            is_near = judged < sigma1
            dist.append(d)
            away.append(a)
            near.append(is_near)
            latched.append((was or judged < sigma2) and is_near)
            # the torque limit and the rate limit around the last torque: [max(-t, x - step), min(t, x + step)]
            if e > 0.0:
                high = x + step
                if t < high:  # noqa: PLR1730 -- min(t, x + step), without the call
                    high = t
                if b + s * e > high:
                    s = (high - b) / e
                    if not s > 0.0:
                        s = 0.0
            elif e < 0.0:
                low = x - step
                if low < -t:  # noqa: PLR1730 -- max(-t, x - step), without the call
                    low = -t
                if b + s * e < low:
                    s = (low - b) / e
                    if not s > 0.0:
                        s = 0.0
        self._latched_list = latched
        return dist, away, near, s

    def _keep_off_limits(self, dyn: ArmDynamics, command: ControlTorque, dist_l: list[float],
                         away_l: list[float], near_l: list[bool]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(compensation, σ's own torque, what is left of the task's) while some joint is near a limit."""
        cfg, dq = self.config, dyn.dq
        dist, away, near = np.array(dist_l), np.array(away_l), np.array(near_l)
        self._latched = np.array(self._latched_list)
        nullspace = NullSpace(command.J)
        latched = self._latched.any()
        acc_task = np.dot(dyn.Minv, command.task)
        acc_task = self._reroute(acc_task, near & (away * acc_task < 0.0), nullspace)
        k = cfg.restoring_stiffness
        damping = 2.0 * np.sqrt(k)  # the restoring PD's, critical
        if latched:  # σ2: the task yields to braking as far as a latched joint still closes in
            closing = float(np.max(-away[self._latched] * dq[self._latched]))
            keep = min(1.0, max(0.0, 1.0 - closing / cfg.yield_speed))
            acc_task = keep * acc_task + (1.0 - keep) * (-damping * dq)
            acc_task[self._latched] = 0.0
        # The springs only ever push away from a limit: a fast joint is judged near (and may latch) while
        # still farther than σ1, where a spring towards σ1 would drive it at the limit; there only the
        # damping acts, which brakes it.
        inside = np.maximum(cfg.sigma1 - dist, 0.0)
        push = np.where(near, away * cfg.nullspace_stiffness * inside - 2.0 * np.sqrt(cfg.nullspace_stiffness) * dq,
                        0.0)
        acc_safe = nullspace.project(push)
        self.counters.nullspace += 1
        if latched:
            restore = away * k * inside - damping * dq
            acc_safe[self._latched] = restore[self._latched]
            self.counters.restoring += 1
        return command.bias, np.dot(dyn.M, acc_safe), np.dot(dyn.M, acc_task)

    def _reroute(self, acc: np.ndarray, towards: np.ndarray, nullspace: NullSpace) -> np.ndarray:
        """Stop the task's acceleration of the ``towards`` joints, through the null space if it can.

        Adding a null-space acceleration leaves the task's TCP acceleration as it was, so the task
        is kept whole; only a joint the null space barely reaches (e.g. a wrist roll) has its
        component removed outright, which does bend the task.
        """
        for j in np.flatnonzero(towards):
            unit = np.zeros_like(acc)
            unit[j] = 1.0
            column = nullspace.project(unit)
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
        step, limit = self.max_torque_step, self._torque_limit
        # Plain floats, as in _zones: the same IEEE operations as the numpy expressions, in a third of the time.
        last = self._last.tolist()
        lo = [max(-t, x - step) for t, x in zip(limit, last)]
        hi = [min(t, x + step) for t, x in zip(limit, last)]
        base = bias.tolist()
        if safe is not None:
            urgent = any(self._latched_list)
            extra = safe.tolist()
            beta = _largest_scale(base, extra, [-t for t in limit] if urgent else lo, limit if urgent else hi)
            self.counters.safety_scaled += int(beta < 1.0)
            base = [b + beta * e for b, e in zip(base, extra)]
        extra = task.tolist()
        alpha = _largest_scale(base, extra, lo, hi)
        self.counters.task_scaled += int(alpha < 1.0)
        # clipped again: compensation alone may be too big
        return np.array([_clamp(b + alpha * e, t) for b, e, t in zip(base, extra, limit)])


def _clamp(x: float, t: float) -> float:
    """np.clip's value for one float."""
    return min(max(x, -t), t)


def _largest_scale(base: list[float], extra: list[float], lo: list[float], hi: list[float]) -> float:
    """The largest s ∈ [0, 1] with lo ≤ base + s·extra ≤ hi wherever base itself is inside.

    Plain floats: for 7 joints a Python loop costs a third of the equivalent numpy expression.
    """
    s = 1.0
    for b, e, low, high in zip(base, extra, lo, hi):
        if e > 0.0 and b + s * e > high:
            s = max(0.0, (high - b) / e)
        elif e < 0.0 and b + s * e < low:
            s = max(0.0, (low - b) / e)
    return s
