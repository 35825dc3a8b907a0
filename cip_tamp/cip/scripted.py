"""A CIP whose π is scripted, not learned: it follows the part's articulation model with the hand.

Why ship one: it is the template for user-written skills (anything with ``spec``, ``policy``,
``initiation`` and ``success`` is a CIP, see :mod:`cip_tamp.cip.interface`), and a privileged baseline
to compare learned skills against. Once Γ holds the handle, π asks the articulation model where the
handle will be ``lead`` metres further along its joint and sends the hand there, keeping the grasp
offset it started with, through the same 13-D impedance action a learned policy uses. The learning
experts (:mod:`cip_tamp.learning.experts`) pull with it too once they hold the handle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cip_tamp.action_config import WORLD_READING, ActionConfig
from cip_tamp.cip.interface import InitiationSet, Policy
from cip_tamp.cip.observation import observed_part_frame
from cip_tamp.cip.spec import SkillSpec
from cip_tamp.control import encode_action, grip_mirrored
from cip_tamp.scene.conditions import travel_fraction
from cip_tamp.world import World


class HandleFollower:
    """π(observation) → action, written as ``reading`` says (its skill's ``spec.action.config``);
    :meth:`start` binds it to one part of one world before each execution."""

    def __init__(self, lead: float = 0.04, stiffness: tuple[float, float] = (250.0, 150.0),
                 reading: ActionConfig = WORLD_READING, towards: float | None = None) -> None:
        self.lead, self.stiffness, self.reading, self.target = lead, stiffness, reading, towards
        self.world: World | None = None

    def start(self, world: World, part: str, towards: float | None = None) -> None:
        """Bind to ``part`` with the hand already holding its handle: the grasp offset is kept from here.
        ``towards``: the fraction of travel to drive the joint to (0 closed, 1 open); default: the one given
        at construction, else open (a scripted closing skill is ``HandleFollower(towards=0.0)``)."""
        self.world, self.part = world, part
        self.towards = towards if towards is not None else self.target
        self.object, self.part_spec = world.scene.part(part)
        X_WH, X_WT = self.handle_pose(), world.proprioception().X_WT
        self.X_HT = X_WH.inverse() * X_WT
        self.mirrored = grip_mirrored(X_WT.rotation, X_WH.rotation)  # as PolicyPhase.reset decides it
        self.part_axes = observed_part_frame(world, part).axes if self.reading.frame == "part" else None

    def handle_pose(self, joint: float | None = None) -> pin.SE3:
        """X_WH of the handle with the part's joint at ``joint`` (default: where it is now)."""
        q = self.world.object_joint_state(self.part)[0] if joint is None else joint
        joints = dict(self.world.object(self.object.name).joint_positions(), **{self.part_spec.joint: q})
        return self.object.link_poses(joints)[self.part_spec.handle_link]

    def _lead(self, q: float) -> float:
        """Joint increment moving the handle ``lead`` metres towards open, or towards ``towards`` (rad or m)."""
        eps = 1e-3
        speed = np.linalg.norm(self.handle_pose(q + eps).translation - self.handle_pose(q).translation) / eps
        sign = self.part_spec.open - self.part_spec.closed
        if self.towards is not None:
            sign *= self.towards - travel_fraction(q, self.part_spec.closed, self.part_spec.open)
        return math.copysign(self.lead / max(speed, 1e-3), sign)

    def __call__(self, observation: np.ndarray | None = None) -> np.ndarray:
        if self.world is None:
            raise RuntimeError("HandleFollower.start(world, part) must be called before the first action")
        X_WT = self.world.proprioception().X_WT
        q = self.world.object_joint_state(self.part)[0]
        target = self.handle_pose(q + self._lead(q)) * self.X_HT
        kp, kr = np.full(3, self.stiffness[0]), np.full(3, self.stiffness[1])
        return encode_action(X_WT, target, kp, kr, 1.0, self.reading, self.mirrored, self.part_axes)


@dataclass(frozen=True)
class ScriptedSkill:
    """A CIP whose π is a callable (e.g. :class:`HandleFollower`); β is the spec's joint test."""

    spec: SkillSpec
    policy: Policy
    initiation: InitiationSet | None = None
