"""Success β and failure B of one CIP execution, judged once per control step on plain evidence.

β: the object's joint has moved at least ``threshold`` (rad or m) from its closed end towards its
open end (the domain's ``open`` predicate, ``domains/<domain>/predicates.yaml``, is a fraction of
the part's travel; :class:`cip_tamp.cip.runner.PolicyPhase` converts it). B is task-general, and
always says why: any arm joint within ``joint_limit_margin`` (5°) of a limit; contact with the
object lost for ``contact_lost_steps`` consecutive steps; stuck -- the object moved less than
``stuck_progress`` over ``stuck_steps`` consecutive steps while the policy pushed; time-out after
``timeout_steps``.

β is checked first (a task that is done is done, even if the same step also timed out), then the
joint limit (the hard constraint), contact, stuck and time-out.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple

import numpy as np

from cip_tamp.robot import RobotSpec
from cip_tamp.scene.articulation import Part
from cip_tamp.schema import require


class Reason(str, Enum):
    RUNNING = "running"
    SUCCESS = "success"
    JOINT_LIMIT = "joint_limit"
    CONTACT_LOST = "contact_lost"
    STUCK = "stuck"
    TIMEOUT = "timeout"


class Verdict(NamedTuple):
    """The judgement of one step: why it ended (or that it did not) and the evidence, in words."""

    reason: Reason
    step: int
    detail: str = ""

    @property
    def done(self) -> bool:
        return self.reason is not Reason.RUNNING

    @property
    def success(self) -> bool:
        return self.reason is Reason.SUCCESS


@dataclass(frozen=True)
class SuccessConfig:
    """β of one task: ``part``'s joint at least ``threshold`` and/or at most ``at_most`` (rad or m) open --
    an opening skill gives the first, a closing one the second, one reaching a band both."""

    part: str
    threshold: float | None = None
    at_most: float | None = None

    def __post_init__(self) -> None:
        require(self.threshold is not None or self.at_most is not None, "threshold", "give threshold and/or at_most")
        require(self.threshold is None or self.threshold > 0, "threshold",
                "expected a positive displacement (rad or m) from closed")
        require(self.at_most is None or self.at_most >= 0, "at_most", "expected a displacement (rad or m) >= 0")

    def reached(self, opening: float) -> bool:
        return ((self.threshold is None or opening >= self.threshold)
                and (self.at_most is None or opening <= self.at_most))

    def describe(self, opening: float) -> str:
        bounds = ([f">= {self.threshold:.3f}"] if self.threshold is not None else []) + (
            [f"<= {self.at_most:.3f}"] if self.at_most is not None else [])
        return f"{self.part} open by {opening:.3f} {' and '.join(bounds)}"


@dataclass(frozen=True)
class FailureConfig:
    """B's thresholds (task-general); steps are control steps (20 Hz by default)."""

    joint_limit_margin: float = math.radians(5.0)
    contact_lost_steps: int = 10
    stuck_steps: int = 20
    stuck_progress: float = 1e-3  # rad or m
    timeout_steps: int = 300

    def __post_init__(self) -> None:
        require(self.joint_limit_margin >= 0, "joint_limit_margin", "expected a non-negative angle in rad")
        for name in ("contact_lost_steps", "stuck_steps", "timeout_steps"):
            require(getattr(self, name) >= 1, name, "expected at least 1 step")
        require(self.stuck_progress > 0, "stuck_progress", "expected a positive displacement")


class StepEvidence(NamedTuple):
    """What one control step shows."""

    q: np.ndarray  # arm joints
    opening: float  # object displacement from closed towards open (rad or m), see :func:`opening`
    in_contact: bool  # the gripper touches the object (e.g. Γ's grasp is held)
    pushing: bool  # the policy commands motion (e.g. a non-zero Δ position)


def opening(part: Part, q: float) -> float:
    """Displacement of ``part``'s joint from closed towards open, in joint units."""
    return (q - part.closed) * math.copysign(1.0, part.open - part.closed)


class Termination:
    """β and B for one execution; stateful (consecutive-step counts), :meth:`reset` between runs."""

    def __init__(self, spec: RobotSpec, success: SuccessConfig, failure: FailureConfig = FailureConfig()) -> None:
        self.success, self.failure = success, failure
        self.lower = np.array(spec.limits.lower) + failure.joint_limit_margin
        self.upper = np.array(spec.limits.upper) - failure.joint_limit_margin
        self.joints = spec.arm_joints
        self.reset()

    def reset(self) -> None:
        self.step = 0
        self._no_contact = 0
        self._pushing: deque[float] = deque(maxlen=self.failure.stuck_steps)

    def update(self, ev: StepEvidence) -> Verdict:
        """Judge one control step."""
        self.step += 1
        f = self.failure
        if self.success.reached(ev.opening):
            return Verdict(Reason.SUCCESS, self.step, self.success.describe(ev.opening))
        bad = np.flatnonzero((ev.q < self.lower) | (ev.q > self.upper))
        if bad.size:
            i = int(bad[0])
            return Verdict(Reason.JOINT_LIMIT, self.step, f"{self.joints[i]} at {ev.q[i]:.3f} rad, within "
                                                          f"{math.degrees(f.joint_limit_margin):.1f} deg of a limit")
        self._no_contact = 0 if ev.in_contact else self._no_contact + 1
        if self._no_contact >= f.contact_lost_steps:
            return Verdict(Reason.CONTACT_LOST, self.step, f"no contact with {self.success.part} for "
                                                           f"{self._no_contact} steps")
        if ev.pushing:
            self._pushing.append(ev.opening)
        else:
            self._pushing.clear()
        if len(self._pushing) == f.stuck_steps and abs(self._pushing[-1] - self._pushing[0]) < f.stuck_progress:
            return Verdict(Reason.STUCK, self.step, f"{self.success.part} moved "
                                                    f"{abs(self._pushing[-1] - self._pushing[0]):.4f} in "
                                                    f"{f.stuck_steps} pushing steps")
        if self.step >= f.timeout_steps:
            return Verdict(Reason.TIMEOUT, self.step, f"{self.step} steps without success")
        return Verdict(Reason.RUNNING, self.step)
