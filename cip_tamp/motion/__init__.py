"""Motion: the planning scene (pinocchio + coal / python-fcl), OMPL planning, timing, head and tail.

Planning only: it stands on its own model of the robot and scene and never asks the simulator
(running a trajectory is :mod:`cip_tamp.control.execution`'s job)."""

from cip_tamp.motion.approach import (
    HeadPlan,
    approach_axis,
    approach_path,
    handle_grasp,
    plan_head,
    pregrasp_pose,
    time_path,
)
from cip_tamp.motion.chain import ArmMotions, Retreat, home_configuration, plan_clear, plan_home, plan_retreat
from cip_tamp.motion.errors import (
    ApproachBlocked,
    GoalInCollision,
    GoalUnreachable,
    MotionPlanningError,
    OutsideJointLimits,
    PlanningEvidence,
    PlanningTimeout,
    StartInCollision,
)
from cip_tamp.motion.ompl_planner import JointPath, plan_joint_path
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.profile import PlannerProfile, available_profiles, load_profile
from cip_tamp.motion.self_collision import DisabledPairs, SelfCollisionConfig, disabled_pairs
from cip_tamp.motion.timing import Trajectory, time_parameterize

__all__ = [
    "ApproachBlocked",
    "ArmMotions",
    "DisabledPairs",
    "GoalInCollision",
    "GoalUnreachable",
    "HeadPlan",
    "JointPath",
    "MotionPlanningError",
    "OutsideJointLimits",
    "PlannerProfile",
    "PlanningEvidence",
    "PlanningScene",
    "PlanningTimeout",
    "Retreat",
    "SelfCollisionConfig",
    "StartInCollision",
    "Trajectory",
    "approach_axis",
    "approach_path",
    "available_profiles",
    "disabled_pairs",
    "handle_grasp",
    "home_configuration",
    "load_profile",
    "plan_clear",
    "plan_head",
    "plan_home",
    "plan_joint_path",
    "plan_retreat",
    "pregrasp_pose",
    "time_parameterize",
    "time_path",
]
