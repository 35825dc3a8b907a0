"""One grasp tried in the simulator: arm placed at its IK solution, Γ closed, a short pull back.

Why a pull: fingers that close on a handle's edge touch it with both pads and still let go as soon
as the arm moves. A grasp holds when, after pulling back along the approach axis, both pads still
press on the handle and the handle has not slid along the pads by more than ``max_slip``. Motion
along the closing axis is not slip: both fingers push with the same capped force, so the pair floats
sideways with a part that moves sideways (a slide on its track) and still holds it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.action_config import TRIAL_CLOSE_STEPS
from cip_tamp.cip.grasp_search import GraspSearch
from cip_tamp.cip.initiation import GraspInitiationSet, Outcome
from cip_tamp.control import ControlLoop, encode_action
from cip_tamp.schema import require

_STIFF = np.full(3, 300.0)


@dataclass(frozen=True)
class TrialConfig:
    close_steps: int = TRIAL_CLOSE_STEPS  # control steps (20 Hz) to close Γ
    pull: float = 0.015  # m, back along the approach axis
    pull_steps: int = 10  # control steps to pull
    max_slip: float = 0.01  # m the handle may move in the hand

    def __post_init__(self) -> None:
        for name in ("close_steps", "pull_steps"):
            require(getattr(self, name) >= 1, name, "expected at least 1 step")
        require(self.pull >= 0, "pull", "expected a non-negative distance")
        require(self.max_slip > 0, "max_slip", "expected a positive distance")


class TrialResult(NamedTuple):
    held: bool
    reason: str  # held, not_closed (no two-pad contact after closing), contact_lost, slipped
    slip: float  # m the handle slid along the pads (TCP x and z) during the pull
    part_motion: float  # the part's joint displacement (rad or m)


def try_grasp(loop: ControlLoop, part: str, q: np.ndarray, config: TrialConfig = TrialConfig()) -> TrialResult:
    """Reset the world (parts closed), put the arm at ``q`` with the fingers open, close Γ and pull."""
    world = loop.world
    world.reset()
    world.set_arm_positions(q, world.robot.spec.gripper.max_width)
    loop.reset()
    obj, pt = world.scene.part(part)
    q_part0 = world.object_joint_state(part)[0]

    def hold(X_WD: pin.SE3) -> None:
        X_WT = world.proprioception().X_WT
        loop.step(encode_action(X_WT, X_WD, _STIFF, _STIFF, 1.0, loop.config.action))

    X_WG = world.proprioception().X_WT
    for _ in range(config.close_steps):
        hold(X_WG)
    if not loop.gripper.grasp(obj.name, pt.handle_link).held:
        return TrialResult(False, "not_closed", 0.0, 0.0)
    X_TH0 = X_WG.actInv(world.link_pose(obj.name, pt.handle_link))
    for k in range(1, config.pull_steps + 1):
        hold(X_WG * pin.SE3(np.eye(3), np.array([0.0, 0.0, -config.pull * k / config.pull_steps])))
    X_TH = world.proprioception().X_WT.actInv(world.link_pose(obj.name, pt.handle_link))
    slip = float(np.linalg.norm((X_TH.translation - X_TH0.translation)[[0, 2]]))
    motion = abs(world.object_joint_state(part)[0] - q_part0)
    if not loop.gripper.grasp(obj.name, pt.handle_link).held:
        return TrialResult(False, "contact_lost", slip, motion)
    if slip > config.max_slip:
        return TrialResult(False, "slipped", slip, motion)
    return TrialResult(True, "held", slip, motion)


def learn_from_trials(loop: ControlLoop, part: str, search: GraspSearch, trials: int
                      ) -> tuple[GraspInitiationSet, list[TrialResult]]:
    """An initiation set over ``search``'s reachable grasps, trained on hold trials of the best ``trials``.

    Why: before a skill has run, whether the hand holds the handle at all is the outcome one can
    measure; the classifier then gives every reachable grasp a probability of holding.
    """
    grasps = [search.grasps[r.index] for r in search.reachable]
    results = [try_grasp(loop, part, r.ik.q) for r in search.reachable[:trials]]
    outcomes = [Outcome(i, t.held, t.reason, f"slip {t.slip * 1000:.1f} mm") for i, t in enumerate(results)]
    return GraspInitiationSet(grasps, outcomes=outcomes), results
