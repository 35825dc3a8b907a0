"""Scripted experts for demonstrations (never the policy): they read the part's articulation model.
They drive the part towards the definition's target (:attr:`SkillDefinition.target`): the open or the
closed end, or the middle of β's band.

Why privileged: a demonstration only has to be good, not deployable. Holding a grasp, the expert pulls
with the scripted skill's :class:`~cip_tamp.cip.scripted.HandleFollower`: the articulation model says
where the handle will be a few centimetres further along the joint, and the hand goes there with the
grasp offset it holds, through the same 13-D action the policy uses. From home (``e2e``) it first goes
to the pre-grasp of the best-ranked reachable grasp, approaches, closes.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cip_tamp.action_config import GRASP_CLOSE_STEPS
from cip_tamp.cip.scripted import HandleFollower
from cip_tamp.control import encode_action
from cip_tamp.learning.envs import CipEnv
from cip_tamp.learning.grasps import NoReachableGrasp, candidate_params, start_grasp

LEAD = 0.04  # m the handle target runs ahead along its path
STIFFNESS = (250.0, 150.0)  # position, rotation (1/s²)
REACHED = 0.004  # m: the pre-grasp and grasp count as reached
PASSED = 0.03  # m: an intermediate waypoint counts as passed
JOINT_STEP = 0.25  # rad between the waypoints of the move to the pre-grasp


class ArticulationExpert:
    """π_expert(env) → action; call :meth:`reset` after each ``env.reset``."""

    def __init__(self, env: CipEnv) -> None:
        self.env = env
        self.follower = HandleFollower(LEAD, STIFFNESS, env.reading)

    def reset(self) -> None:
        env = self.env
        self.holding = False
        self.waypoints: list[pin.SE3] = []
        self.closing = 0
        if env.grasp is not None:  # the head already closed the hand on the handle
            self._hold()
            return
        joints = env.world.object(env.scene_object.name).joint_positions()
        X_WH = env.scene_object.link_poses(joints)[env.part.handle_link]
        allowed = frozenset({f"{env.scene_object.name}/{env.part.handle_link}"})
        ps = env.planning_scene()
        pitches = env.task.grasp_pitches
        found = [start_grasp(ps, env.profile, X_WH, allowed, True, i, pitches)
                 for i in range(len(candidate_params(pitches)))]
        found = [g for g in found if g is not None]
        if not found:
            raise NoReachableGrasp("the expert found no reachable grasp from home")
        grasp = max(found, key=lambda g: env.loop.model.manipulability(g.q))
        # TCP waypoints along the joint-space line to the pre-grasp: a straight Cartesian move from home
        # turns the hand through ~90 deg and ran a wrist joint into its limit
        q0, model = env.world.arm_state()[0], env.loop.model
        n = max(1, int(np.ceil(np.max(np.abs(grasp.q_pregrasp - q0)) / JOINT_STEP)))
        self.waypoints = [model.forward_kinematics(q0 + k / n * (grasp.q_pregrasp - q0)) for k in range(1, n + 1)]
        self.waypoints.append(grasp.X_WG)

    def _hold(self) -> None:
        self.follower.start(self.env.world, self.env.part.name, self.env.task.target)
        self.holding = True

    def __call__(self, observation: np.ndarray | None = None) -> np.ndarray:
        if self.holding:
            return self.follower()
        X_WT = self.env.world.proprioception().X_WT
        kp, kr = np.full(3, STIFFNESS[0]), np.full(3, STIFFNESS[1])
        if self.waypoints:
            target = self.waypoints[0]
            if np.linalg.norm(target.translation - X_WT.translation) < (REACHED if len(self.waypoints) <= 2
                                                                         else PASSED):
                self.waypoints.pop(0)
            return encode_action(X_WT, target, kp, kr, -1.0, self.env.reading, self.env.phase.mirrored,
                             self.env.phase.part_axes)
        self.closing += 1
        if self.closing >= GRASP_CLOSE_STEPS:
            self._hold()
        return encode_action(X_WT, X_WT, kp, kr, 1.0, self.env.reading, self.env.phase.mirrored,
                             self.env.phase.part_axes)
