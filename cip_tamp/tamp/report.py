"""What an execution leaves behind: per step, which grasp, how far it got, why it stopped, how long.

Why plain dataclasses written as JSON: a failed run is debugged from its report, so every attempt keeps
its evidence (phase reached, reason, detail, seed) and the file is written atomically.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

from cip_tamp.atomic import write_bytes
from cip_tamp.control import Reason


class Phase(str, Enum):
    """How far a step got, in execution order (a string: the report's JSON holds its value)."""

    INITIATION = "initiation"  # ranking the part's grasps
    HEAD = "head"  # planning and running the transit and approach to a grasp
    GRASP = "grasp"  # closing Γ on the handle
    POLICY = "policy"  # π running until β or B
    TAIL = "tail"  # released and retreated: the step's effects are checked in the re-grounded world
    DONE = "done"  # the effects hold


class Failure(str, Enum):
    """Why a step or an attempt stopped outside π; π's own ending is control's :class:`Reason`."""

    PART_UNREACHABLE = "part_unreachable"  # the arm cannot follow the part as far as β needs (before any motion)
    NO_REACHABLE_GRASP = "no_reachable_grasp"
    NO_HEAD_PLAN = "no_head_plan"
    GRASP_FAILED = "grasp_failed"
    EFFECTS_NOT_HELD = "effects_not_held"


StopReason = Failure | Reason  # both are strings: the JSON holds their values; "" while nothing stopped
_ORDER = list(Phase)


@dataclass
class Attempt:
    """One grasp tried for a step: the furthest phase reached and, if it failed, why."""

    grasp: int  # index among the step's perceived candidates
    score: float  # the smoothed success rate of the skill's own grasp, or the reachability score of a perceived one
    phase: Phase = Phase.HEAD
    success: bool = False
    reason: StopReason | str = ""
    detail: str = ""
    opened_fraction: float = 0.0  # the part's fraction of travel when π stopped
    policy_steps: int = 0
    planning_s: float = 0.0
    execution_s: float = 0.0


@dataclass
class StepReport:
    action: str  # e.g. "open_door door1"
    phase: Phase = Phase.INITIATION  # where the attempt that ended the step stopped (DONE: its effects hold)
    furthest_phase: Phase = Phase.INITIATION  # the furthest any of its attempts got
    success: bool = False  # the effects hold, re-grounded from the world after the step
    failure_reason: StopReason | str = ""  # why the attempt that ended the step stopped (with phase)
    detail: str = ""
    grasp: dict[str, Any] | None = None  # the attempt that ended the step
    candidates: int = 0  # reachable grasps perceived
    attempts: list[Attempt] = field(default_factory=list)
    effects_hold: bool = False
    planning_s: float = 0.0
    execution_s: float = 0.0

    def conclude(self) -> None:
        """The step's outcome from its attempts: phase and reason of the last one (it ended the step;
        pairing another attempt's phase with it told a story no attempt lived), the furthest apart."""
        if not self.attempts:
            return
        last = self.attempts[-1]
        self.success = last.success
        self.grasp = {"index": last.grasp, "score": last.score}
        self.phase = Phase.DONE if last.success else Phase(last.phase)
        self.furthest_phase = max((Phase(a.phase) for a in self.attempts), key=_ORDER.index)
        if self.success:
            self.furthest_phase = Phase.DONE
        else:
            self.failure_reason, self.detail = last.reason, last.detail

    def effects_failed(self, detail: str) -> None:
        """β held and the tail ran, but re-grounding the world does not show the step's effects."""
        self.success, self.effects_hold = False, False
        self.phase = self.furthest_phase = Phase.TAIL
        self.failure_reason, self.detail = Failure.EFFECTS_NOT_HELD, detail

    def failure_text(self) -> str:
        """Where and why the step stopped: ``head: no_head_plan (furthest: policy)``."""
        furthest = f" (furthest: {_text(self.furthest_phase)})" if self.furthest_phase != self.phase else ""
        return f"{_text(self.phase)}: {_text(self.failure_reason)}{furthest}"


def _text(value: str) -> str:
    """An enum's value (a ``str``-mixed :class:`Reason` formats as its name on Python 3.12), else the string."""
    return str(getattr(value, "value", value))


@dataclass
class RunReport:
    goal: str
    seed: int
    plan: list[str] = field(default_factory=list)
    steps: list[StepReport] = field(default_factory=list)
    replans: int = 0
    replan_error: str = ""  # why replanning after a failed step found no plan
    success: bool = False
    failure: str = ""  # run_failure(): the step that finally failed and why
    unexpected_contacts: list[str] = field(default_factory=list)  # arm–scene touches in free-space motions
    task_planning_s: float = 0.0
    wall_time_s: float = 0.0
    sim_time_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def save(self, path: Path | str) -> Path:
        return _save(self.to_dict(), path)


@dataclass
class SequenceReport:
    """Goals run one after another in one world (``run --goal A --goal B``): each goal's own report, and
    the run succeeded only if every goal was reached. Its JSON says ``"format": "goal-sequence"``; a
    single goal's report.json stays a :class:`RunReport`."""

    seed: int
    goals: list[RunReport] = field(default_factory=list)  # the goals run, in order: a failed one is last
    not_run: list[str] = field(default_factory=list)  # the goals after the first that failed
    success: bool = False
    failure: str = ""  # the first goal that failed, and why
    unexpected_contacts: list[str] = field(default_factory=list)  # every goal's, in order
    wall_time_s: float = 0.0
    sim_time_s: float = 0.0

    @classmethod
    def of(cls, seed: int, goals: list[RunReport], not_run: list[str], wall_time_s: float,
           sim_time_s: float) -> SequenceReport:
        failed = next(((k, g) for k, g in enumerate(goals, 1) if not g.success), None)
        failure = f"goal {failed[0]} {failed[1].goal}: {failed[1].failure}" if failed else ""
        return cls(seed, goals, not_run, failed is None and not not_run, failure,
                   [c for g in goals for c in g.unexpected_contacts], wall_time_s, sim_time_s)

    def to_dict(self) -> dict[str, Any]:
        return {"format": "goal-sequence", **dataclasses.asdict(self)}

    def save(self, path: Path | str) -> Path:
        return _save(self.to_dict(), path)


def _save(data: dict[str, Any], path: Path | str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_bytes(path, (json.dumps(data, indent=2) + "\n").encode())
    return path


def run_failure(report: RunReport | SequenceReport) -> str:
    """Why a run failed, in one line ('' if it succeeded). A run stops on a failed step (no replan left,
    or replanning found no plan), so a failed last step is the one that finally failed -- an earlier
    failure a replan redid is not; with every step done, the goal itself did not hold at the end. A step
    refused untried (``part_unreachable``) adds its detail: there is no attempt to look at. A sequence of
    goals names its first failed goal."""
    if report.success:
        return ""
    if isinstance(report, SequenceReport):
        return report.failure
    last = report.steps[-1] if report.steps else None
    if last is None or last.success:
        return "the goal does not hold after the plan ran"
    replan = f"; replanning found no plan: {report.replan_error}" if report.replan_error else ""
    why = f": {last.detail}" if not last.attempts and last.detail else ""  # untried: the detail is all there is
    return f"{last.action} failed at {last.failure_text()}{why}{replan}"
