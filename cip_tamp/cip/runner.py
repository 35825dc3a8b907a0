"""Running π of one CIP: policy steps judged by β and B until either ends the execution.

Why here, shared: the learning environments (one ``step`` per ``gym`` call) and the plan executor (a
whole execution) must judge a step identically -- same evidence, same thresholds -- or a skill that
trained to success would be failed (or passed) differently at plan time.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cip_tamp.cip.interface import Policy
from cip_tamp.cip.observation import BASE_READING, ObservationReading, observed_part_frame, policy_observation
from cip_tamp.control import (
    ActionConfig,
    ControlLoop,
    FailureConfig,
    StepEvidence,
    SuccessConfig,
    Termination,
    Verdict,
    grip_mirrored,
    opening,
)
from cip_tamp.scene.conditions import JointFraction

PUSHING = 0.05  # |Δp| action entries above this count as pushing for B's stuck test


class PolicyStep(NamedTuple):
    verdict: Verdict
    fraction: float  # the part's fraction of travel after the step (0 closed, 1 open)
    held: bool


class PolicyPhase:
    """β and B of one execution of a policy on ``part``; call :meth:`step` once per control step with
    an action read as ``reading`` says (the skill's; default the robot's), given what :meth:`observe`
    returns, read as ``observation`` says (the skill's; default the base frame)."""

    def __init__(self, loop: ControlLoop, part: str, success: float | JointFraction,
                 failure: FailureConfig | None = None, reading: ActionConfig | None = None,
                 observation: ObservationReading = BASE_READING) -> None:
        """``success``: β as a joint test in fractions of travel, or a fraction to reach (open at least)."""
        self.loop, self.part, self.reading, self.observation = loop, part, reading, observation
        self.object, self.part_spec = loop.world.scene.part(part)
        self.travel = abs(self.part_spec.open - self.part_spec.closed)
        test = success if isinstance(success, JointFraction) else JointFraction(at_least=success)
        beta = SuccessConfig(part, None if test.at_least is None else test.at_least * self.travel,
                             None if test.at_most is None else test.at_most * self.travel)
        self.termination = Termination(loop.world.robot.spec, beta, failure or FailureConfig())
        self._held = False  # after the last step: σ keeps a held handle held (SafetyConfig.hold_grasp)
        self.mirrored = False  # the grip frame's half turn, fixed for the execution at reset()
        self.frame = None  # the part frame, if actions or observations are read in it (at reset())
        self.part_axes = None  # its axes, if actions are

    def reset(self) -> None:
        """Call once the hand is where π starts (closed on the handle, or at home for e2e).

        The grip frame's mirror is decided here, once: the hand may turn far with the handle later,
        and one execution must read its actions in one frame."""
        self.termination.reset()
        self._held = self.held()
        world = self.loop.world
        world.activity.phase, world.activity.part = "policy", self.part
        self.mirrored = grip_mirrored(world.proprioception().X_WT.rotation,
                                      world.link_pose(self.object.name, self.part_spec.handle_link).rotation)
        in_part = (self.reading or self.loop.config.action).frame == "part"
        self.frame = observed_part_frame(world, self.part) if in_part or self.observation.frame == "part" else None
        self.part_axes = self.frame.axes if in_part else None

    def observe(self) -> np.ndarray:
        """π's observation now, in the layout and frame it was trained with."""
        return policy_observation(self.loop.world, self.part, self.observation, self.frame)

    def fraction(self) -> float:
        q, _ = self.loop.world.object_joint_state(self.part)
        return float(np.clip(opening(self.part_spec, q) / self.travel, -1.0, 2.0))

    def held(self) -> bool:
        return self.loop.gripper.grasp(self.object.name, self.part_spec.handle_link).held

    def step(self, action: np.ndarray) -> PolicyStep:
        action = np.asarray(action, dtype=float)
        self.loop.step(action, reading=self.reading, holding=self._held, mirrored=self.mirrored,
                       part_axes=self.part_axes)
        q, _ = self.loop.world.arm_state()
        held, fraction = self.held(), self.fraction()
        self._held = held
        pushing = bool(np.max(np.abs(action[:3])) > PUSHING)
        verdict = self.termination.update(StepEvidence(q, fraction * self.travel, held, pushing))
        return PolicyStep(verdict, fraction, held)


def run_policy(phase: PolicyPhase, policy: Policy) -> tuple[PolicyStep, int]:
    """π until β or B; returns the last step and the number of control steps taken. A policy with a
    ``start(world, part)`` method (stateful or scripted ones) is told where it acts first."""
    phase.reset()
    start = getattr(policy, "start", None)
    if start is not None:
        start(phase.loop.world, phase.part)
    steps = 0
    while True:
        result = phase.step(policy(phase.observe()))
        steps += 1
        if result.verdict.done:
            return result, steps


class FollowThrough(NamedTuple):
    steps: int
    q_deepest: np.ndarray  # the arm where the part was furthest into ``until``
    turned_back: bool  # the part ended more than the slack short of that


def follow_through(phase: PolicyPhase, policy: Policy, until: JointFraction, max_steps: int,
                   slack: float = 0.01) -> FollowThrough:
    """After β, π acts on until the part's fraction of travel passes ``until`` (β tightened by a margin),
    ``max_steps`` pass, or π takes the part back out of ``until`` by more than ``slack`` from the deepest
    it got (B still ends it should the part fall back out of β and fail a test).
    Why: releasing the handle and backing off can move the part back, and a part stopped right at β then
    no longer satisfies the effect π had just made true. Why the turn-back stop: past β, π acts where its
    training episodes never went (they end at β); the shipped open_door, run on, turned a door it held
    back from 0.83 to 0.62 of its travel (kitchen_two_right seed 8)."""
    depth = until.depth(phase.fraction())
    deepest, q_deepest, steps = depth, phase.loop.world.arm_state()[0], 0
    while steps < max_steps and depth < 0.0 and depth >= deepest - slack:
        result = phase.step(policy(phase.observe()))
        steps += 1
        depth = until.depth(phase.fraction())
        if depth > deepest:
            deepest, q_deepest = depth, phase.loop.world.arm_state()[0]
        if result.verdict.done and not result.verdict.success:
            break
    return FollowThrough(steps, q_deepest, depth < deepest - slack)
