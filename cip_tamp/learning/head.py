"""Bring the hand to a start grasp: by executing the head in the world, or by teleporting (training).

Why both: evaluation and the shipped skills start where the head's motion plan (OMPL transit to the
pre-grasp, then the straight approach) actually leaves the arm; training resets by teleporting to the
same grasp configuration because it is ~10× cheaper. ``tests/test_learning_env.py`` checks the two give
the same start state (TCP within a few mm, the grasp held).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pinocchio as pin

from cip_tamp.control import ControlLoop, JointTrajectory
from cip_tamp.motion import PlannerProfile, PlanningScene, plan_joint_path, time_parameterize
from cip_tamp.robot import IKConfig, solve_ik

StartMode = Literal["teleport", "head"]


def _timed(profile: PlannerProfile, scene: PlanningScene, waypoints: np.ndarray, dt: float) -> JointTrajectory:
    limits = scene.robot.spec.limits
    vel = np.asarray(limits.velocity) * profile.timing.velocity_scale
    acc = np.asarray(limits.acceleration or limits.velocity) * profile.timing.acceleration_scale
    return JointTrajectory(*time_parameterize(waypoints, vel, acc).sampled(dt))


def pregrasp(scene: PlanningScene, profile: PlannerProfile, X_WG: pin.SE3, q_grasp: np.ndarray) -> np.ndarray:
    """The pre-grasp on the grasp's IK branch: backed off along the approach axis, seeded from ``q_grasp``."""
    axis = np.asarray(profile.approach.approach_axis, dtype=float)
    X_WP = X_WG * pin.SE3(np.eye(3), -profile.approach.pre_grasp_distance * axis / np.linalg.norm(axis))
    return solve_ik(scene.robot, X_WP, q_grasp, config=IKConfig(restarts=1, solutions=1))[0].q


def execute_head(loop: ControlLoop, scene: PlanningScene, profile: PlannerProfile, q_pre: np.ndarray,
                 q_grasp: np.ndarray, seed: int) -> None:
    """Transit from the current configuration to the pre-grasp (OMPL), then approach the grasp, fingers open."""
    world = loop.world
    path = plan_joint_path(scene, world.arm_state()[0], q_pre, profile, seed)
    dt = 1.0 / world.config.control_hz
    loop.track(_timed(profile, scene, path.waypoints, dt))
    loop.track(_timed(profile, scene, np.array([q_pre, q_grasp]), dt), settle=0.3)


def move_to_grasp(loop: ControlLoop, mode: StartMode, scene: PlanningScene, profile: PlannerProfile,
                  q_pre: np.ndarray, q_grasp: np.ndarray, seed: int) -> None:
    """Open hand at the grasp configuration, by ``mode``; σ's state restarts from there."""
    world = loop.world
    width = world.robot.spec.gripper.max_width
    if mode == "teleport":
        world.set_arm_positions(q_grasp, width)
    else:
        world.command_gripper(width)
        execute_head(loop, scene, profile, q_pre, q_grasp, seed)
    loop.reset()
