"""Executing a task plan in the world, zero-shot: for each step, grasp from I, head, Γ, π, tail.

Per plan step: perceive the part and rank its reachable grasps by the skill's initiation set I; plan
the head from wherever the arm is (after the previous skill's retreat -- so the previous tail and this
head are one stitched motion plan), approach, close Γ, run π until β or B, open, retreat. A failed
attempt falls back to the next grasp (up to ``max_grasps``), and so does one whose part fell back out of
β after release; after each step the state is re-grounded from the world and the step's effects
checked; if they do not hold the task is replanned from the re-grounded state (up to ``max_replans``);
the run ends with a transit home. Before any motion of a plan, a step whose part the arm cannot follow
as far as β needs fails at once (:mod:`~cip_tamp.tamp.travel_reach`). The robot moves only under
control: nothing is teleported. This module orchestrates only: the grasps are ranked by
:mod:`~cip_tamp.tamp.grasp_choice`, motions planned by :class:`~cip_tamp.motion.ArmMotions` and run by
:mod:`~cip_tamp.control.execution`, Γ and π by :mod:`~cip_tamp.tamp.skill_attempt`.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from cip_tamp.cip.interface import CIP
from cip_tamp.control import ControlLoop, ExecutionReport, back_off, execute, execute_all, open_gripper
from cip_tamp.motion import (
    ArmMotions,
    HeadPlan,
    MotionPlanningError,
    PlanningScene,
    approach_axis,
    load_profile,
)
from cip_tamp.pddl import Formula, Not, ground_formula
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.contacts import unexpected_touches
from cip_tamp.tamp.executor_config import ExecutorConfig
from cip_tamp.tamp.grasp_choice import ranked_grasps
from cip_tamp.tamp.grounding import GroundedState, ground, holds
from cip_tamp.tamp.leaving import back_off_distance, free_arm, touching
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.plan_geometry import PlanGeometry
from cip_tamp.tamp.planner import Plan, PlanningError, PlanStep, plan_task
from cip_tamp.tamp.report import Attempt, Failure, Phase, RunReport, StepReport, run_failure
from cip_tamp.tamp.scene_view import SceneView
from cip_tamp.tamp.skill_attempt import executable, grasp_and_run
from cip_tamp.tamp.travel_reach import scene_fraction
from cip_tamp.world import World


class Executor:
    """Runs task plans for one world; keeps its controller and planning scene across steps."""

    def __init__(self, world: World, library: SkillLibrary, domain: PlanningDomain,
                 config: ExecutorConfig | None = None, seed: int = 0) -> None:
        self.world, self.library, self.domain, self.seed = world, library, domain, seed
        self.config = ExecutorConfig() if config is None else config
        self.loop = ControlLoop(world)
        self.profile = load_profile(self.config.motion_profile)
        self.planning_scene = PlanningScene(self.loop.model, world.scene, self.profile.collision,
                                            self.world.object_joint_positions())
        self.motions = ArmMotions(self.planning_scene, self.profile)
        self._touches: list[str] = []
        self._released: frozenset[str] = frozenset()  # the part the hand last let go of (contacts.py)
        self._runnable: dict[str, CIP] = {}
        self.geometry = PlanGeometry(self.planning_scene, self.profile, self._part, self._sync)

    # ---- state -----------------------------------------------------------------------------------
    def _sync(self) -> None:
        self.planning_scene.sync(self.world.object_joint_positions())

    def plan(self, goal: Formula) -> Plan:
        """The task plan from the world as it is, its steps ordered so the parts opened first do not block
        the later steps' grasps where the plan allows (:class:`~cip_tamp.tamp.plan_geometry.PlanGeometry`)."""
        plan = plan_task(self.domain, self.library, SceneView.from_world(self.world), goal)
        return self.geometry.ordered(plan, goal, self.library)

    def _part(self, step: PlanStep) -> tuple[CIP, str]:
        """The step's skill ready to run (made so once per executor: binding π loads its weights), its part."""
        if step.skill not in self._runnable:
            self._runnable[step.skill] = executable(self.library.get(step.skill))
        skill = self._runnable[step.skill]
        return skill, step.binding[skill.spec.success.object]

    def _refused(self, plan: Plan, report: RunReport, on_step: Callable[[StepReport], None] | None) -> bool:
        """Before any of ``plan``'s motions: whether a step's part cannot be followed by the arm as far as
        its β needs -- then that step is reported failed, untried."""
        refusal = self.geometry.refusal(plan)
        if refusal is not None:
            report.steps.append(refusal)
            if on_step is not None:
                on_step(refusal)
        return refusal is not None

    def _record(self, reports: list[ExecutionReport]) -> float:
        self._touches += unexpected_touches(reports, self._released)
        return sum(r.duration_s for r in reports)

    # ---- one step --------------------------------------------------------------------------------
    def _attempt(self, skill: CIP, part: str, grasp, score: float, seed: int) -> Attempt:
        attempt = Attempt(grasp.index, score)
        obj, pt = self.world.scene.part(part)
        allowed = frozenset({f"{obj.name}/{pt.handle_link}"})
        t0 = time.perf_counter()
        try:
            head = self._plan_head(grasp.X_WG, allowed, seed, grasp.ik.q)
        except MotionPlanningError as err:
            attempt.reason, attempt.detail = Failure.NO_HEAD_PLAN, str(err)
            attempt.planning_s = time.perf_counter() - t0
            return attempt
        attempt.planning_s = time.perf_counter() - t0
        t1 = time.perf_counter()
        self._record(execute_all(self.loop, head.segments()))
        grasp_and_run(self.loop, skill, part, self.config, attempt)
        # the fingers may rest against the part itself (a door's panel) when π stops: the retreat may
        # leave it (a finger within the planner's padding of the panel refused every retreat)
        self._released = allowed | {f"{obj.name}/{pt.link}"}
        self._retreat(self._released, seed)
        attempt.execution_s = time.perf_counter() - t1
        return attempt

    def _plan_head(self, X_WG: pin.SE3, allowed: frozenset[str], seed: int, q_grasp: np.ndarray) -> HeadPlan:
        """The head from where the last retreat ended (stitched: one transit from release to pre-grasp);
        if no such plan exists, the arm is sent home and the head planned from there. ``q_grasp`` (the
        reachability ranking's configuration, the one training starts from) is the IK branch tried first."""
        self._sync()
        try:
            return self.motions.head(self.world.arm_state()[0], X_WG, allowed, seed, q_grasp)
        except MotionPlanningError:
            if not self._go_home(seed):
                raise
        self._sync()
        return self.motions.head(self.world.arm_state()[0], X_WG, allowed, seed, q_grasp)

    def _retreat(self, allowed: frozenset[str], seed: int) -> None:
        """The tail: open Γ and back off along the approach axis. The next skill's head plans on from
        the retreat's end (one stitched transit); after the last skill the arm is sent home from there."""
        self._record([open_gripper(self.loop)])
        self._sync()
        try:
            retreat = self.motions.retreat(self.world.arm_state()[0], allowed, seed)
        except MotionPlanningError:  # no planned way out: back off compliantly, as far as is clear
            distance = back_off_distance(self.planning_scene, self.world.arm_state()[0], self.profile, allowed, seed)
            if distance > 0.0:
                self._record([back_off(self.loop, approach_axis(self.profile), distance)])
            return
        self._record([execute(self.loop, retreat, "retreat")])

    def execute_step(self, step: PlanStep, seed: int) -> StepReport:
        """The step's grasps tried (:meth:`_try_grasps`), then the world re-grounded: the step succeeded
        only if its effects hold -- β can hold while the part springs back on release, or a skill's β
        may be weaker than the effect its PDDL action claims."""
        report = self._try_grasps(step, seed)
        report.conclude()
        if report.success and (missing := self._effects_missing(step)):
            verb = "does" if len(missing) == 1 else "do"
            report.effects_failed(f"re-grounded after the step, {' and '.join(missing)} {verb} not hold")
        report.effects_hold = report.success
        return report

    def _try_grasps(self, step: PlanStep, seed: int) -> StepReport:
        """Up to ``max_grasps`` grasps tried with the hand; each re-perceives the part first (a failed
        attempt may have moved it), so a fallback grasp is planned to where the handle is now. A grasp
        with no head plan is skipped without counting (the arm has not moved), up to ``max_candidates``."""
        report = StepReport(str(step))
        skill, part = self._part(step)
        self.world.activity.step, self.world.activity.part = str(step), part  # a recording's caption and camera
        tried: set[tuple] = set()
        executed, looked_from_home = 0, False
        while executed < self.config.max_grasps and len(report.attempts) < self.config.max_candidates:
            k = len(report.attempts)
            t0 = time.perf_counter()
            self._sync()
            ranked, rejected = ranked_grasps(self.world, self.planning_scene, skill, part, tried)
            report.planning_s += time.perf_counter() - t0
            if k == 0:
                report.candidates = len(ranked)
            if not ranked and not looked_from_home and self._away_from_home():
                # the arm may hide the part from the cameras or block its grasps: look again from home
                self._go_home(seed)
                looked_from_home = True
                continue
            if not ranked:
                if k == 0:
                    report.failure_reason = Failure.NO_REACHABLE_GRASP
                    report.detail = f"no reachable grasp on {part}'s handle (filters: {rejected})"
                break
            best = ranked[0]
            tried.add(best.key)
            attempt = self._attempt(skill, part, best.grasp, float(best.score), seed + k)
            report.attempts.append(attempt)
            report.planning_s += attempt.planning_s
            report.execution_s += attempt.execution_s
            if attempt.success and not self._fell_back(step, skill, part, attempt):
                break
            if attempt.reason != Failure.NO_HEAD_PLAN:
                executed += 1
                self._go_home(seed + k)  # a safe start for the next grasp: heads plan well from home
        return report

    def _fell_back(self, step: PlanStep, skill: CIP, part: str, attempt: Attempt) -> bool:
        """Whether the part π left in β is out of β after release with the step's effects missing (it
        slipped or sprang back): then ``attempt`` failed in its tail and another grasp is worth a try. A β
        that still holds under missing effects is weaker than the effects: every grasp would end there."""
        self._sync()
        now = scene_fraction(self.planning_scene, part)
        if skill.spec.success.joint(now) or not self._effects_missing(step):
            return False
        attempt.success, attempt.phase, attempt.reason = False, Phase.TAIL, Failure.EFFECTS_NOT_HELD
        attempt.detail = f"{part} fell back to {now:.2f} of its travel after release ({skill.spec.success.joint})"
        return True

    # ---- whole runs ------------------------------------------------------------------------------
    def _state(self) -> GroundedState:
        return ground(self.domain, SceneView.from_world(self.world))

    def _effects_missing(self, step: PlanStep) -> list[str]:
        """Re-ground from the world: the step's effects (adds true, deletes false) that do not hold now."""
        spec = self.library.get(step.skill).spec.pddl
        state = self._state()
        effects = (*spec.add_atoms, *(Not(a) for a in spec.delete_atoms))
        return [str(ground_formula(e, state.objects, state.types, step.binding))
                for e in effects if not holds(e, state, step.binding)]

    def _away_from_home(self, tolerance: float = 0.05) -> bool:
        home = np.asarray(self.world.robot.spec.home, dtype=float)
        return bool(np.max(np.abs(self.world.arm_state()[0] - home)) > tolerance)

    def _go_home(self, seed: int = 0) -> bool:
        """The transit home from where the last retreat ended; without one (after a compliant back-off)
        the arm is first freed and retreats from wherever it is. Returns whether it got home."""
        if not self._away_from_home():
            return True
        if self.motions.last_retreat is None:
            self._released |= touching(self.world)  # left touching by the skill's own phases: left now
            self._record(free_arm(self.loop, self.planning_scene, self.motions, seed))
        try:
            transit = self.motions.home(self.world.arm_state()[0], seed)
        except MotionPlanningError:
            return False
        self._record([execute(self.loop, transit, "transit")])
        return True

    def _replan(self, goal: Formula, report: RunReport) -> Plan | None:
        """A new plan from the re-grounded world after a failed step; None when no replan is left or
        none is found (why is kept in the report)."""
        if report.replans >= self.config.max_replans:
            return None
        report.replans += 1
        try:
            plan = self.plan(goal)
        except PlanningError as err:
            report.replan_error = str(err)
            return None
        report.plan += [f"(replan) {s}" for s in plan.steps]
        return plan

    def run(self, goal_text: str, goal: Formula, on_step: Callable[[StepReport], None] | None = None) -> RunReport:
        """Plan ``goal`` from the grounded world and execute it; ``on_step`` sees each step's report."""
        t0, sim0, touched = time.perf_counter(), self.world.time, len(self._touches)
        report = RunReport(goal_text, self.seed)
        plan = self.plan(goal)  # a goal no skill reaches raises here: nothing has moved yet
        report.plan = [str(s) for s in plan.steps]
        report.task_planning_s = plan.grounding_s + plan.planning_s
        stopped = self._refused(plan, report, on_step)
        queue, k = [] if stopped else list(plan.steps), 0
        while queue:
            step = queue.pop(0)
            step_report = self.execute_step(step, self.seed + 100 * k)
            k += 1
            report.steps.append(step_report)
            if on_step is not None:
                on_step(step_report)
            if step_report.success:
                continue
            plan = self._replan(goal, report)
            if plan is None or self._refused(plan, report, on_step):
                stopped = True
                break
            queue = list(plan.steps)
        self._go_home(self.seed)
        report.success = not stopped and holds(goal, self._state())
        report.failure = run_failure(report)
        report.unexpected_contacts = self._touches[touched:]  # this goal's only: one executor runs a sequence
        report.wall_time_s = time.perf_counter() - t0
        report.sim_time_s = self.world.time - sim0
        return report
