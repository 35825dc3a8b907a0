"""Typed motion-planning failures, each carrying the evidence the executor needs to decide.

Why typed: "start in collision" means re-sync or recover, "goal unreachable" means try the next grasp,
"time-out" may be worth a retry with another seed. Every one records the query (start, goal), which
check failed, OMPL's status, the time spent and the seed, and prints as one line.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cip_tamp.errors import CipTampError


@dataclass(frozen=True)
class PlanningEvidence:
    start: np.ndarray | None
    goal: object  # a joint vector or an SE3 target
    check: str  # which check failed: "start", "goal", "ik", "planner", "approach"
    status: str  # OMPL's planner status, or "not run"
    elapsed_s: float
    seed: int
    colliding_pairs: tuple[tuple[str, str], ...] = field(default=())


class MotionPlanningError(CipTampError):
    """Base of every planning failure; ``evidence`` holds the query and what failed."""

    what = "motion planning failed"

    def __init__(self, evidence: PlanningEvidence, detail: str = "") -> None:
        self.evidence = evidence
        pairs = f"; colliding: {', '.join('/'.join(p) for p in evidence.colliding_pairs[:3])}" if evidence.colliding_pairs else ""
        extra = f" ({detail})" if detail else ""
        super().__init__(f"{self.what}{extra}: check '{evidence.check}', status {evidence.status}, "
                         f"{evidence.elapsed_s * 1000:.1f} ms, seed {evidence.seed}{pairs}")


class StartInCollision(MotionPlanningError):
    what = "start configuration is in collision"


class GoalInCollision(MotionPlanningError):
    what = "goal configuration is in collision"


class OutsideJointLimits(MotionPlanningError):
    what = "configuration outside the joint limits (the goal: inside them by the profile's margin)"


class GoalUnreachable(MotionPlanningError):
    what = "goal pose is unreachable by IK"


class PlanningTimeout(MotionPlanningError):
    what = "no path found within the time limit"


class ApproachBlocked(MotionPlanningError):
    what = "straight Cartesian approach or retreat is infeasible"
