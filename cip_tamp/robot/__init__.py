"""The robot layer: RobotSpec (data), RobotModel (pinocchio) and inverse kinematics."""

from cip_tamp.robot.ik import IKConfig, IKSolution, NoIKSolution, solve_ik
from cip_tamp.robot.model import RobotModel
from cip_tamp.robot.spec import GripperSpec, JointLimits, RobotSpec, available_robots, load_robot_spec

__all__ = [
    "GripperSpec",
    "IKConfig",
    "IKSolution",
    "JointLimits",
    "NoIKSolution",
    "RobotModel",
    "RobotSpec",
    "available_robots",
    "load_robot_spec",
    "solve_ik",
]
