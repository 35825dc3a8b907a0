"""One goal executed in one freshly sampled scene: world, library, executor, report, recording.

Why a function of its own: ``cip-tamp run``, ``demo`` and ``evaluate`` (also inside Ray workers) and the
examples must all execute a goal the same way, down to where the report and the recording land.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

from cip_tamp.pddl import Formula
from cip_tamp.scene.planning_domain import load_planning_domain
from cip_tamp.tamp.executor import Executor, ExecutorConfig
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.report import RunReport, StepReport
from cip_tamp.world import World
from cip_tamp.world.recorder import Recorder


@dataclass(frozen=True)
class RunRequest:
    domain: str
    goal_text: str
    goal: Formula
    seed: int = 0
    skills: Path | None = None  # skill library folder (default: the data folder's skills/)
    out: Path | None = None  # where report.json (and run.gif) go; None: nowhere
    record: bool = False
    gui: bool = False
    config: ExecutorConfig = field(default_factory=ExecutorConfig)


def execute_goal(request: RunRequest, on_step: Callable[[StepReport], None] | None = None,
                 library: SkillLibrary | None = None) -> RunReport:
    """Sample the scene for ``request.seed``, plan the goal over the library and execute it."""
    library = library if library is not None else SkillLibrary.load(request.skills)
    with World.from_domain(request.domain, seed=request.seed, gui=request.gui) as world:
        executor = Executor(world, library, load_planning_domain(request.domain), request.config, request.seed)
        recorder = Recorder(world) if request.record else None
        with recorder or nullcontext():
            report = executor.run(request.goal_text, request.goal, on_step)
    if request.out is not None:
        report.save(Path(request.out) / "report.json")
        if recorder is not None and recorder.count:
            recorder.save(Path(request.out) / "run.gif")
    return report
