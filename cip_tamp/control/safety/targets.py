"""σ's target filters: once per control step, before the OSC holds a new 13-D target and Γ acts on it.

Each filter takes a target and returns a :class:`Filtered` one that says whether it acted, so the
envelope counts what acted without the filters holding any counters (mink's limits, likewise, return a
typed constraint and leave the composing to one place).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cip_tamp.control.action import OSCTarget


class Filtered(NamedTuple):
    """A filter's output: the target to hold and whether the filter changed it."""

    target: OSCTarget
    acted: bool


class StiffnessCap:
    """Each stiffness entry at most the robot's cap: a stiffer target would need torques σ must then scale
    down every physics step, and a stiff arm in contact is what breaks things."""

    def __init__(self, max_stiffness: tuple[float, float]) -> None:
        self._cap = np.repeat(max_stiffness, 3)  # [position ×3, rotation ×3], as OSCTarget.stiffness

    def apply(self, target: OSCTarget) -> Filtered:
        if (target.stiffness > self._cap).any():
            return Filtered(target._replace(stiffness=np.minimum(target.stiffness, self._cap)), True)
        return Filtered(target, False)


class GraspHold:
    """While the hand holds the part π acts on, a release (gripper entry ≤ 0) is read as "close".

    Why in σ: every contact skill fails the moment it lets go (B's contact-lost test), so a release during
    π is never part of a task, only of a policy that has not learned yet; letting go is Γ's, after β.
    """

    def apply(self, target: OSCTarget, holding: bool) -> Filtered:
        if not holding or target.gripper > 0.0:
            return Filtered(target, False)
        return Filtered(target._replace(gripper=1.0), True)
