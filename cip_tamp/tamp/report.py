"""What an execution leaves behind: per step, which grasp, how far it got, why it stopped, how long.

Why plain dataclasses written as JSON: a failed run is debugged from its report, so every attempt keeps
its evidence (phase reached, reason, detail, seed) and the file is written atomically.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cip_tamp.atomic import write_bytes

PHASES = ("initiation", "head", "grasp", "policy", "tail", "done")


@dataclass
class Attempt:
    """One grasp tried for a step: the furthest phase reached and, if it failed, why."""

    grasp: int  # index among the step's perceived candidates
    score: float  # I(g) of the skill's initiation set, or the reachability score (manipulability × limits) without one
    phase: str = "head"
    success: bool = False
    reason: str = ""
    detail: str = ""
    opened_fraction: float = 0.0  # the part's fraction of travel when π stopped
    policy_steps: int = 0
    planning_s: float = 0.0
    execution_s: float = 0.0


@dataclass
class StepReport:
    action: str  # e.g. "open_door door1"
    phase: str = "initiation"
    success: bool = False
    failure_reason: str = ""
    detail: str = ""
    grasp: dict[str, Any] | None = None  # the attempt that ended the step
    candidates: int = 0  # reachable grasps perceived
    attempts: list[Attempt] = field(default_factory=list)
    effects_hold: bool = False
    planning_s: float = 0.0
    execution_s: float = 0.0


@dataclass
class RunReport:
    goal: str
    seed: int
    plan: list[str] = field(default_factory=list)
    steps: list[StepReport] = field(default_factory=list)
    replans: int = 0
    success: bool = False
    failure: str = ""
    unexpected_contacts: list[str] = field(default_factory=list)  # arm–scene touches in free-space motions
    task_planning_s: float = 0.0
    wall_time_s: float = 0.0
    sim_time_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def save(self, path: Path | str) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_bytes(path, (json.dumps(self.to_dict(), indent=2) + "\n").encode())
        return path
