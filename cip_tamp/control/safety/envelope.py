"""SafetyEnvelope: σ's stages composed in order, with σ's one set of counters.

Once per control step the target filters (stiffness cap, then grasp hold) act on the new target; every
physics step the joint-limit guard, then the torque budget act on the controller's torque: σ's own
torque has priority over the task's. The stages return what they did and the envelope counts it, so the
counters live in one place (callers reset them by assigning a fresh :class:`SafetyCounters`).
``enabled: false`` (the paper's "no safety" ablation) passes the controller's torque and targets through.
"""

from __future__ import annotations

import numpy as np

from cip_tamp.control.action import OSCTarget
from cip_tamp.control.dynamics import ArmDynamics, ControlTorque
from cip_tamp.control.safety.config import SafetyConfig, SafetyCounters
from cip_tamp.control.safety.joint_limits import JointLimitGuard
from cip_tamp.control.safety.targets import GraspHold, StiffnessCap
from cip_tamp.control.safety.torque import TorqueBudget
from cip_tamp.robot import RobotSpec


class SafetyEnvelope:
    """σ for one robot; ``dt`` is the physics step."""

    def __init__(self, spec: RobotSpec, config: SafetyConfig, dt: float) -> None:
        self.config = config
        self.counters = SafetyCounters()
        self.stiffness_cap = StiffnessCap(config.max_stiffness)
        self.grasp_hold = GraspHold()
        self.joint_limits = JointLimitGuard(spec, config)
        self.torque_budget = TorqueBudget(spec.limits.torque, config.torque_rate_limit, dt)

    def reset(self, torque: np.ndarray) -> None:
        """Start a new episode from ``torque`` (e.g. gravity at rest), so the rate limit does not sag."""
        self.joint_limits.reset()
        self.torque_budget.reset(torque)
        self.counters = SafetyCounters()

    def cap_target(self, target: OSCTarget) -> OSCTarget:
        """Apply the stiffness caps to a new target (once per control step)."""
        if not self.config.enabled:
            return target
        out = self.stiffness_cap.apply(target)
        self.counters.stiffness_capped += out.acted
        return out.target

    def keep_grasp(self, target: OSCTarget, holding: bool) -> OSCTarget:
        """Close the gripper instead of opening it while ``holding`` (once per control step)."""
        if not (self.config.enabled and self.config.hold_grasp):
            return target
        out = self.grasp_hold.apply(target, holding)
        self.counters.release_refused += out.acted
        return out.target

    def filter(self, dyn: ArmDynamics, command: ControlTorque) -> np.ndarray:
        """The torque to send this physics step."""
        if not self.config.enabled:
            return command.total
        counters = self.counters
        guarded = self.joint_limits.guard(dyn, command)
        if guarded is None:  # the usual case: only the torque and rate limits act
            fitted = self.torque_budget.fit(command.bias, command.task)
        else:
            counters.task_rerouted += guarded.rerouted
            counters.task_blocked += guarded.blocked
            counters.nullspace += 1
            counters.restoring += guarded.restoring
            fitted = self.torque_budget.fit(command.bias, guarded.task, guarded.safe, urgent=guarded.restoring)
            counters.safety_scaled += fitted.safety_scaled
        counters.task_scaled += fitted.task_scaled
        return fitted.torque
