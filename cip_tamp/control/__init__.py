"""Control: the 13-D variable-impedance OSC action, joint-space tracking (running planned trajectories), σ, Γ, β/B."""

from cip_tamp.action_config import ACTION_FRAMES, ActionConfig, ActionFrame
from cip_tamp.control.action import (
    ACTION_DIM,
    ActionError,
    OSCTarget,
    decode_action,
    encode_action,
    grip_mirrored,
)
from cip_tamp.control.dynamics import ArmDynamics, ArmDynamicsModel, ControlTorque
from cip_tamp.control.execution import ExecutionReport, Hold, back_off, execute, execute_all, open_gripper
from cip_tamp.control.gripper import Grasp, GraspController, GripperConfig
from cip_tamp.control.joint_impedance import JointImpedanceConfig, JointTrajectory, joint_impedance_torque
from cip_tamp.control.loop import ControlConfig, ControlLoop, ControlStep, load_control_config
from cip_tamp.control.osc import OSCConfig, osc_torque, pose_error
from cip_tamp.control.safety import SafetyConfig, SafetyCounters, SafetyEnvelope
from cip_tamp.control.termination import (
    FailureConfig,
    Reason,
    StepEvidence,
    SuccessConfig,
    Termination,
    Verdict,
    opening,
)

__all__ = [
    "ACTION_DIM",
    "ACTION_FRAMES",
    "ActionConfig",
    "ActionError",
    "ActionFrame",
    "ArmDynamics",
    "ArmDynamicsModel",
    "ControlConfig",
    "ControlLoop",
    "ControlStep",
    "ControlTorque",
    "ExecutionReport",
    "FailureConfig",
    "Grasp",
    "GraspController",
    "GripperConfig",
    "Hold",
    "JointImpedanceConfig",
    "JointTrajectory",
    "OSCConfig",
    "OSCTarget",
    "Reason",
    "SafetyConfig",
    "SafetyCounters",
    "SafetyEnvelope",
    "StepEvidence",
    "SuccessConfig",
    "Termination",
    "Verdict",
    "back_off",
    "decode_action",
    "encode_action",
    "execute",
    "execute_all",
    "grip_mirrored",
    "joint_impedance_torque",
    "load_control_config",
    "open_gripper",
    "opening",
    "osc_torque",
    "pose_error",
]
