"""Motion: the planning scene (pinocchio + coal / python-fcl), OMPL planning, timing, head and tail."""

from cip_tamp.motion.approach import (
    HeadPlan,
    TailPlan,
    approach_path,
    handle_grasp,
    plan_head,
    plan_tail,
    pregrasp_pose,
    time_path,
)
from cip_tamp.motion.errors import (
    ApproachBlocked,
    Evidence,
    GoalInCollision,
    GoalUnreachable,
    MotionPlanningError,
    OutsideJointLimits,
    PlanningTimeout,
    StartInCollision,
)
from cip_tamp.motion.ompl_planner import JointPath, plan_joint_path
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.profile import PlannerProfile, available_profiles, load_profile
from cip_tamp.motion.self_collision import DisabledPairs, SelfCollisionConfig, disabled_pairs
from cip_tamp.motion.timing import Trajectory, time_parameterize

__all__ = [
    "ApproachBlocked", "DisabledPairs", "Evidence", "GoalInCollision", "GoalUnreachable", "HeadPlan", "JointPath",
    "MotionPlanningError", "OutsideJointLimits", "PlannerProfile", "PlanningScene", "PlanningTimeout", "SelfCollisionConfig",
    "StartInCollision", "TailPlan", "Trajectory", "approach_path", "available_profiles", "disabled_pairs",
    "handle_grasp", "load_profile", "plan_head", "plan_joint_path", "plan_tail", "pregrasp_pose", "time_parameterize",
    "time_path",
]
