"""ControlLoop: runs the controllers at the physics rate between 20 Hz policy steps.

Why its own class above ``World``: the world steps physics and reads sensors; what torque to send
each physics step is control's business. Per policy step the loop decodes the 13-D action at the
measured TCP pose, applies σ's stiffness caps and commands Γ once, then for every physics substep
reads the joints, evaluates the OSC (holding that target), passes it through σ, sends the torque
and steps. The commanded torques are kept (``last_torque``, ``ControlStep.peak_torque``): PyBullet
does not report what was commanded, and the world clips to the limits again before applying.
Poses are in the robot base frame, which is the world frame for a robot at the origin.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from cip_tamp.action_config import ActionConfig
from cip_tamp.control.action import OSCTarget, decode_action
from cip_tamp.control.dynamics import ArmDynamics, ArmDynamicsModel, ControlTorque
from cip_tamp.control.gripper import GraspController, GripperConfig
from cip_tamp.control.joint_impedance import JointImpedanceConfig, JointTrajectory, joint_impedance_torque
from cip_tamp.control.osc import OSCConfig, OSCLaw
from cip_tamp.control.safety import SafetyConfig, SafetyEnvelope
from cip_tamp.robot import RobotModel
from cip_tamp.robot.spec import robots_dir
from cip_tamp.schema import load_yaml
from cip_tamp.world import World


@dataclass(frozen=True)
class ControlConfig:
    """Per robot, ``domains/robots/control/<robot>.yaml`` (beside, not inside, the RobotSpec: the
    spec is what the arm *is*, this is how cip-tamp drives it; a sub-folder keeps it out of the robot list)."""

    action: ActionConfig = field(default_factory=ActionConfig)
    osc: OSCConfig = field(default_factory=OSCConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    gripper: GripperConfig = field(default_factory=GripperConfig)
    joint_impedance: JointImpedanceConfig = field(default_factory=JointImpedanceConfig)


def control_config_path(robot: str) -> Path:
    return robots_dir() / "control" / f"{robot}.yaml"


def load_control_config(robot: str) -> ControlConfig:
    """The robot's control configuration, or the defaults when it has no file."""
    path = control_config_path(robot)
    return load_yaml(ControlConfig, path) if path.exists() else ControlConfig()


class ControlStep(NamedTuple):
    target: OSCTarget
    peak_torque: np.ndarray  # largest |τ| commanded per joint over the substeps (before the world's clip)


class ControlLoop:
    """Drives one World's arm and gripper through its public API."""

    def __init__(self, world: World, config: ControlConfig | None = None) -> None:
        spec = world.robot.spec
        self.world = world
        self.config = load_control_config(spec.name) if config is None else config
        self.model = RobotModel(spec)
        self.dynamics = ArmDynamicsModel(self.model)
        self.safety = SafetyEnvelope(spec, self.config.safety, world.dt)
        self.gripper = GraspController(world, self.config.gripper)
        self._osc = OSCLaw(self.config.osc)
        self.last_torque = np.zeros(spec.dof)
        self.reset()

    def reset(self) -> None:
        """Call after ``world.reset`` or a teleport: σ's rate limit starts from gravity at rest."""
        q, _ = self.world.arm_state()
        gravity = self.dynamics.at(q, np.zeros_like(q)).bias
        self.safety.reset(gravity)
        self.gripper.reset()
        self.last_torque = gravity

    def _substep(self, command: ControlTorque, dyn: ArmDynamics, disturb: Callable[[], None] | None = None
                 ) -> np.ndarray:
        tau = self.safety.filter(dyn, command)
        self.world.set_arm_torques(tau)
        if disturb is not None:
            disturb()
        self.world.step_physics(1)
        self.last_torque = tau
        return tau

    def step(self, action: np.ndarray, disturb: Callable[[], None] | None = None,
             reading: ActionConfig | None = None, holding: bool = False, mirrored: bool = False,
             part_axes: np.ndarray | None = None) -> ControlStep:
        """One policy step: hold the action's target for ``physics_hz / control_hz`` physics steps.

        ``disturb`` runs before every physics step (external forces last one step in PyBullet);
        ``reading`` is how the action is read (a learned skill's own; default the robot's ``action``);
        ``holding``: the hand holds the part it acts on, so σ keeps it closed; ``mirrored``: the
        grip frame's half turn applies (:func:`~cip_tamp.control.action.grip_mirrored`); ``part_axes``: the
        part frame's axes (read in that frame only).
        """
        q, dq = self.world.arm_state()
        dyn = self.dynamics.at(q, dq)  # also the first substep's: nothing moves before it
        target = decode_action(action, dyn.X_WT, reading or self.config.action, mirrored, part_axes)
        target = self.safety.keep_grasp(self.safety.cap_target(target), holding)
        self.gripper.command(target.gripper)
        self._osc.hold(target)
        taus = []
        for i in range(self.world.config.substeps):
            if i:
                dyn = self.dynamics.at(*self.world.arm_state())
            taus.append(self._substep(self._osc(dyn), dyn, disturb))
        return ControlStep(target, np.max(np.abs(taus), axis=0))

    def track(self, trajectory: JointTrajectory, settle: float = 0.0) -> np.ndarray:
        """Follow a joint trajectory with joint impedance at the physics rate (plus ``settle`` s); the
        peak |τ| per joint."""
        steps = int(np.ceil((trajectory.duration + settle) / self.world.dt))
        peak = np.zeros(self.model.spec.dof)
        for k in range(steps):
            q_d, dq_d = trajectory.sample(trajectory.times[0] + k * self.world.dt)
            q, dq = self.world.arm_state()
            dyn = self.dynamics.at(q, dq)
            command = joint_impedance_torque(dyn, q_d, dq_d, self.config.joint_impedance)
            peak = np.maximum(peak, np.abs(self._substep(command, dyn)))
        return peak
