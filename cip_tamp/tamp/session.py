"""Goals executed in one freshly sampled scene: world, library, executor, report, recording.

Why a function of its own: ``cip-tamp run``, ``demo`` and ``evaluate`` (also inside Ray workers) and the
examples must all execute goals the same way, down to where the report and the recording land. Several
goals run in order in the same world, each planned from the world the previous one left.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

from cip_tamp.pddl import Formula
from cip_tamp.scene.planning_domain import load_planning_domain
from cip_tamp.tamp.executor import Executor, ExecutorConfig
from cip_tamp.tamp.goals import Goal
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.planner import PlanningError
from cip_tamp.tamp.report import RunReport, SequenceReport, StepReport
from cip_tamp.world import World
from cip_tamp.world.recorder import Recorder


@dataclass(frozen=True)
class RunRequest:
    domain: str
    goal_text: str
    goal: Formula
    seed: int = 0
    skills: tuple[Path, ...] | None = None  # library folders, lowest priority first (None: SkillLibrary.load()'s)
    out: Path | None = None  # where report.json (and run.gif) go; None: nowhere
    record: bool = False
    gui: bool = False
    config: ExecutorConfig = field(default_factory=ExecutorConfig)
    later_goals: tuple[Goal, ...] = ()  # run after ``goal``, in order, in the same world

    @property
    def goals(self) -> tuple[Goal, ...]:
        return (Goal(self.goal_text, self.goal), *self.later_goals)

    @property
    def goals_text(self) -> str:
        """All goals in one line: ``(open door1) then (open drawer1)``."""
        return " then ".join(g.text for g in self.goals)


def execute_goal(request: RunRequest, on_step: Callable[[StepReport], None] | None = None,
                 library: SkillLibrary | None = None,
                 on_goal: Callable[[int, RunReport], None] | None = None) -> RunReport | SequenceReport:
    """Sample the scene for ``request.seed``, plan each goal over the library and execute it; ``on_goal``
    sees each goal's report (numbered from 1). One goal gives its :class:`RunReport` (the report.json
    format of a single goal), several a :class:`SequenceReport`."""
    if library is None:
        library = SkillLibrary.load() if request.skills is None else SkillLibrary.layered(request.skills)
    with World.from_domain(request.domain, seed=request.seed, gui=request.gui) as world:
        executor = Executor(world, library, load_planning_domain(request.domain), request.config, request.seed)
        recorder = Recorder(world) if request.record else None
        with recorder or nullcontext():
            report = _run_goals(executor, request.goals, on_step, on_goal)
    if request.out is not None:
        report.save(Path(request.out) / "report.json")
        if recorder is not None and recorder.count:
            recorder.save(Path(request.out) / "run.gif")
    return report


def _run_goals(executor: Executor, goals: tuple[Goal, ...], on_step: Callable[[StepReport], None] | None,
               on_goal: Callable[[int, RunReport], None] | None) -> RunReport | SequenceReport:
    """The goals in order until one fails. The first goal's planning error propagates (nothing has moved
    yet: bad input); a later goal with no plan from the world as it is now fails the run, reported."""
    t0, sim0 = time.perf_counter(), executor.world.time
    done: list[RunReport] = []
    for k, goal in enumerate(goals, 1):
        try:
            report = executor.run(goal.text, goal.formula, on_step)
        except PlanningError as err:
            if k == 1:
                raise
            report = RunReport(goal.text, executor.seed, failure=f"no plan from the world as goal {k - 1} "
                                                                  f"left it: {err}")
        done.append(report)
        if on_goal is not None:
            on_goal(k, report)
        if not report.success:
            break
    if len(goals) == 1:
        return done[0]
    return SequenceReport.of(executor.seed, done, [g.text for g in goals[len(done):]],
                             time.perf_counter() - t0, executor.world.time - sim0)
