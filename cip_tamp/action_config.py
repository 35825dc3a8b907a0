"""The 13-D action vector: its layout, how it is read (scales, the frame of its motion and stiffness
entries), and the closing of Γ every grasp starts with.

On its own (no pinocchio) because a skill file records the layout and the reading its policy was
trained with (``SkillSpec.action``) and planning loads skill files without the controller. The
:class:`ActionConfig` defaults are the reading every skill had before the frame and the stiffness floor
existed (world axes, no floor), so an older file without them still runs as it was trained; a robot's
control file (``domains/robots/control/<robot>.yaml``) sets the scales and floor new skills train with,
and :data:`TRAINING_FRAME` their frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from cip_tamp.schema import require

ACTION_NAMES: tuple[str, ...] = ("dx", "dy", "dz", "rx", "ry", "rz", "kpx", "kpy", "kpz", "krx", "kry", "krz",
                                 "gripper")  # Δ position, Δ axis-angle, position and rotation stiffness, Γ
ACTION_DIM = len(ACTION_NAMES)
GRIPPER = ACTION_NAMES.index("gripper")  # > 0 closes Γ, otherwise opens it
# Control steps (20 Hz) that close Γ on a handle. Two choices, each with its reason:
# before π takes over (the env and the executor), 8: π then keeps Γ closed, so it only has to have
# closed; a hold trial (cip/grasp_trial.py), 10: it judges the grasp right after closing, before a pull.
GRASP_CLOSE_STEPS = 8
TRIAL_CLOSE_STEPS = 10

# the robot base's axes; the hand's own at its measured pose; the hand's turned half a turn about its
# approach axis when its x axis points down the held bar (the grasp's mirrored wrist roll reads alike);
# the part's own, mirrored for a left-hinged door (cip_tamp.scene.part_frame)
ActionFrame = Literal["world", "tcp", "grip", "part"]
ACTION_FRAMES: tuple[str, ...] = get_args(ActionFrame)
# what new policies are trained in (TrainArgs, SweepArgs, the env) unless told otherwise; files that
# record no frame are read in ActionConfig's default frame, the world's (the reading before frames)
TRAINING_FRAME: ActionFrame = "tcp"


def close_action() -> np.ndarray:
    """The action that holds the hand where it is (at mid stiffness) and closes Γ."""
    a = np.zeros(ACTION_DIM)
    a[GRIPPER] = 1.0
    return a


@dataclass(frozen=True)
class ActionConfig:
    """Scales of the 13-D action (the paper's), its stiffness floor and its frame."""

    max_translation: float = 0.025  # m per control step
    max_rotation: float = 0.25  # rad per control step
    max_stiffness: float = 300.0  # 1/s², position and rotation
    # 1/s² at action −1; above 0 every axis stays damped (D = 2√K): at 0 a saturated policy left the
    # wrist undamped and lost the door handle, while the exploration noise it trained with never did
    min_stiffness: float = 0.0
    frame: ActionFrame = "world"

    def __post_init__(self) -> None:
        for name in ("max_translation", "max_rotation", "max_stiffness"):
            require(getattr(self, name) > 0, name, "expected a positive number")
        require(0.0 <= self.min_stiffness < self.max_stiffness, "min_stiffness",
                f"expected a number in [0, max_stiffness = {self.max_stiffness})")
        require(self.frame in ACTION_FRAMES, "frame",
                f"unknown action frame {self.frame!r}; expected one of {', '.join(ACTION_FRAMES)}")


WORLD_READING = ActionConfig()  # the defaults: the paper's scales in world axes, no floor
