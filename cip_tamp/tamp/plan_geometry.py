"""The geometric checks a task plan gets before it runs, on the executor's planning scene.

Why apart from the executor: the task planner knows no geometry, and these two questions are asked of a
whole plan before the arm moves -- can the arm follow each step's part as far as its β needs
(:mod:`~cip_tamp.tamp.travel_reach`), and which order of the steps keeps the parts opened first out of
the way of the later steps' grasps (:mod:`~cip_tamp.tamp.step_order`). The executor runs the steps.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence

from cip_tamp.cip.interface import CIP
from cip_tamp.motion import PlannerProfile, PlanningScene
from cip_tamp.pddl import Formula
from cip_tamp.tamp.grasp_choice import approach_free
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.planner import Plan, PlanStep
from cip_tamp.tamp.report import Failure, StepReport
from cip_tamp.tamp.step_order import ordered
from cip_tamp.tamp.travel_reach import first_gap, follows_free, planned_positions


class PlanGeometry:
    """Checks on ``scene``; ``part`` gives a step's runnable skill and the part its β tests, ``sync``
    poses the scene as the world is (the checks pose it otherwise for a while, and sync it back)."""

    def __init__(self, scene: PlanningScene, profile: PlannerProfile, part: Callable[[PlanStep], tuple[CIP, str]],
                 sync: Callable[[], None]) -> None:
        self.scene, self.profile, self.part, self.sync = scene, profile, part, sync
        self._blocked: dict[tuple[str, frozenset[str]], bool] = {}  # one ordering's answers: asked again and again

    def ordered(self, plan: Plan, goal: Formula, library: SkillLibrary) -> Plan:
        """``plan`` with its steps in the order :func:`~cip_tamp.tamp.step_order.ordered` gives."""
        self._blocked.clear()  # the world has moved since the last plan
        steps = ordered(plan.steps, plan.state, goal, lambda s: library.get(s.skill).spec.pddl, self.blocked)
        return dataclasses.replace(plan, steps=tuple(steps))

    def blocked(self, step: PlanStep, before: Sequence[PlanStep]) -> bool:
        """Whether, with the parts as ``before`` leaves them, no grasp of the step's skill has a free approach
        or none follows its part to β with the arm free of the other parts (the answer depends on which
        steps come before, not on their order)."""
        key = (str(step), frozenset(str(s) for s in before))
        if key not in self._blocked:
            self._blocked[key] = self._check(step, before)
        return self._blocked[key]

    def _check(self, step: PlanStep, before: Sequence[PlanStep]) -> bool:
        self.sync()
        self.scene.sync(planned_positions(self.scene, [self.part(s) for s in before]))
        try:
            skill, part = self.part(step)
            return not (approach_free(self.scene, self.profile, skill, part) and follows_free(self.scene, skill, part))
        finally:
            self.sync()

    def refusal(self, plan: Plan) -> StepReport | None:
        """The first step whose part the arm cannot follow as far as its β needs, as a failed step report
        (untried: no attempts), or None."""
        steps = [self.part(step) for step in plan.steps]
        t0 = time.perf_counter()
        self.sync()
        found = first_gap(self.scene, steps)
        if found is None:
            return None
        k, gap = found
        return StepReport(str(plan.steps[k]), failure_reason=Failure.PART_UNREACHABLE, detail=str(gap),
                          planning_s=time.perf_counter() - t0)
