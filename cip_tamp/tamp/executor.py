"""Executing a task plan in the world, zero-shot: for each step, grasp from I, head, Γ, π, tail.

Per plan step: perceive the part and rank its reachable grasps by the skill's initiation set I; plan
the head from wherever the arm is (after the previous skill's retreat -- so the previous tail and this
head are one stitched motion plan), approach, close Γ, run π until β or B, open, retreat. A failed
attempt falls back to the next grasp (up to ``max_grasps``); after each step the state is re-grounded
from the world and the step's effects checked; if they do not hold the task is replanned from the
re-grounded state (up to ``max_replans``); the run ends with a transit home. The robot moves only under
control: nothing is teleported.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.cip.grasp_search import find_grasps
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.reachability import ReachableGrasp, reachable_grasps
from cip_tamp.cip.runnable import runnable
from cip_tamp.cip.runner import PolicyPhase, follow_through, run_policy
from cip_tamp.control import ControlLoop, FailureConfig, encode_action
from cip_tamp.errors import CipTampError
from cip_tamp.motion import (
    HeadPlan,
    MotionPlanningError,
    PlanningScene,
    TailPlan,
    load_profile,
    plan_head,
    plan_joint_path,
    plan_tail,
    time_parameterize,
    time_path,
)
from cip_tamp.motion.execute import ExecutionReport, execute, execute_head, open_gripper
from cip_tamp.pddl import Formula, Not, ground_formula
from cip_tamp.perception import PerceptionError
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.schema import require
from cip_tamp.tamp.grounding import GroundedState, evaluate, ground
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.planner import Plan, PlanningError, PlanStep, plan_task
from cip_tamp.tamp.report import Attempt, RunReport, StepReport, run_failure
from cip_tamp.tamp.scene_view import SceneView
from cip_tamp.world import World

FREE_SPACE_PHASES = ("transit",)  # motions that must not touch anything

HOME_PLAN_SEEDS = 3  # planner seeds tried for the transit home when no tail could be planned


@dataclass(frozen=True)
class ExecutorConfig:
    """How hard the executor tries before it gives up, and the controller settings it runs π with."""

    max_grasps: int = 5  # grasps tried (the hand sent to them) per step before replanning
    max_candidates: int = 20  # grasps planned for per step: those without a head plan cost no motion
    max_replans: int = 1
    close_steps: int = 8  # control steps holding still while Γ closes on the handle
    policy_timeout_steps: int = 300  # B's time-out for π (15 s at 20 Hz)
    # Past β, π goes on until the part is this much further open (fraction of travel), for at most
    # follow_through_steps: releasing and backing off moved kitchen parts back by up to 0.08.
    release_margin: float = 0.06
    follow_through_steps: int = 15
    motion_profile: str = "default"

    def __post_init__(self) -> None:
        require(self.max_grasps >= 1, "max_grasps", "expected at least 1")
        require(self.max_candidates >= 1, "max_candidates", "expected at least 1")
        require(self.max_replans >= 0, "max_replans", "expected 0 or more")
        require(self.close_steps >= 1, "close_steps", "expected at least 1")
        require(self.release_margin >= 0.0, "release_margin", "expected a non-negative fraction of travel")
        require(self.follow_through_steps >= 0, "follow_through_steps", "expected 0 or more")


class Candidate(NamedTuple):
    grasp: ReachableGrasp
    key: tuple  # identifies the grasp across re-perceptions (so a fallback never retries it)
    score: float  # smoothed success rate of a skill's own grasp, or the reachability score


def _rounded(features: np.ndarray) -> tuple:
    """A perceived grasp's identity: its object-frame features at 1 cm / 0.1 resolution."""
    return tuple(np.round(np.asarray(features) / np.r_[np.full(3, 0.01), np.full(6, 0.1), 0.01]).astype(int))


class SkillNotExecutable(CipTampError):
    """A registered skill that can be planned with but not run (no policy bound)."""


def _bound(skill: CIP) -> CIP:
    """The skill ready to run (:func:`~cip_tamp.cip.runnable.runnable`): π bound, I rebuilt from its data."""
    try:
        return runnable(skill)
    except CipTampError as err:
        raise SkillNotExecutable(f"skill '{skill.spec.name}' cannot be executed: {err}") from None


class Executor:
    """Runs task plans for one world; keeps its controller and planning scene across steps."""

    def __init__(self, world: World, library: SkillLibrary, domain: PlanningDomain,
                 config: ExecutorConfig = ExecutorConfig(), seed: int = 0) -> None:
        self.world, self.library, self.domain, self.config, self.seed = world, library, domain, config, seed
        self.loop = ControlLoop(world)
        self.profile = load_profile(config.motion_profile)
        self.planning_scene = PlanningScene(self.loop.model, world.scene, self.profile.collision,
                                            self._joint_positions())
        self._touches: list[str] = []
        self._last_tail: TailPlan | None = None

    # ---- state -----------------------------------------------------------------------------------
    def _joint_positions(self) -> dict[str, dict[str, float]]:
        return {name: o.joint_positions() for name, o in self.world.objects.items()}

    def _sync(self) -> None:
        self.planning_scene.sync(self._joint_positions())

    def plan(self, goal: Formula) -> Plan:
        return plan_task(self.domain, self.library, SceneView.from_world(self.world), goal)

    def _record(self, reports: list[ExecutionReport]) -> float:
        for r in reports:
            if r.phase in FREE_SPACE_PHASES:
                self._touches += [f"{r.phase}: {link} touched {obj}/{olink}" for link, obj, olink in sorted(r.touches)]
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
            attempt.reason, attempt.detail = "no_head_plan", str(err)
            attempt.planning_s = time.perf_counter() - t0
            return attempt
        attempt.planning_s = time.perf_counter() - t0
        t1 = time.perf_counter()
        self._record(execute_head(self.loop, head))
        self._last_tail = None  # the arm has left where that tail's retreat ended
        attempt.phase = self.world.activity.phase = "grasp"
        close = np.zeros(13)
        close[12] = 1.0
        for _ in range(self.config.close_steps):
            self.loop.step(close)
        success_fraction = skill.spec.success.fraction
        phase = PolicyPhase(self.loop, part, success_fraction,
                            FailureConfig(timeout_steps=self.config.policy_timeout_steps), skill.spec.action.config)
        if not phase.held():
            attempt.reason, attempt.detail = "grasp_failed", "the fingers did not close on the handle"
        else:
            attempt.phase = "policy"
            result, attempt.policy_steps = run_policy(phase, skill.policy)
            attempt.success = result.verdict.success
            if attempt.success:
                attempt.policy_steps += follow_through(phase, skill.policy,
                                                       min(1.0, success_fraction + self.config.release_margin),
                                                       self.config.follow_through_steps)
            attempt.reason, attempt.detail = result.verdict.reason.value, result.verdict.detail
            attempt.opened_fraction = phase.fraction()
        # the fingers may rest against the part itself (a door's panel) when π stops: the retreat may
        # leave it (a finger within the planner's padding of the panel refused every retreat)
        self._retreat(allowed | {f"{obj.name}/{pt.link}"}, seed)
        attempt.execution_s = time.perf_counter() - t1
        return attempt

    def _plan_head(self, X_WG: pin.SE3, allowed: frozenset[str], seed: int, q_grasp: np.ndarray) -> HeadPlan:
        """The head from where the last retreat ended (stitched: one transit from release to pre-grasp);
        if no such plan exists, the tail's transit home is executed and the head planned from home.
        ``q_grasp`` (the reachability ranking's configuration, the one training starts from) is the
        IK branch tried first."""
        self._sync()
        q_now, _ = self.world.arm_state()
        start = q_now
        if self._last_tail is not None:  # plan from the retreat's planned end; the tracker is within mm of it
            q_end = self._last_tail.retreat.waypoints[-1]
            start = q_end if np.max(np.abs(q_now - q_end)) < 0.05 else q_now
        try:
            return plan_head(self.planning_scene, start, X_WG, self.profile, allowed, seed, q_grasp)
        except MotionPlanningError:
            if not self._go_home(seed):
                raise
        self._sync()
        return plan_head(self.planning_scene, self.world.arm_state()[0], X_WG, self.profile, allowed, seed, q_grasp)

    def _retreat(self, allowed: frozenset[str], seed: int) -> None:
        """The tail: open Γ and back off along the approach axis. The next skill's head plans on from
        the retreat's end (one stitched transit); after the last skill the tail's transit goes home."""
        self._record([open_gripper(self.loop)])
        self._sync()
        q_now, _ = self.world.arm_state()
        try:
            self._last_tail = plan_tail(self.planning_scene, q_now, self.profile, allowed_contact=allowed, seed=seed)
        except MotionPlanningError:
            # No planned way out (e.g. the hand rests against the door it opened): back off compliantly.
            self._last_tail = None
            self._back_off()
            return
        self._record([execute(self.loop, self._last_tail.retreat, "retreat")])

    def _back_off(self, distance: float = 0.12, steps: int = 12) -> None:
        """Move the open hand back along its approach axis under the impedance controller: soft, so
        it slides off whatever it leans on, where a planned (stiff) retreat would be refused."""
        axis = np.asarray(self.profile.approach.approach_axis, dtype=float)
        X_WT0 = self.world.proprioception().X_WT
        kp, kr = np.full(3, 150.0), np.full(3, 50.0)
        for k in range(1, steps + 1):
            X_WD = X_WT0 * pin.SE3(np.eye(3), -distance * k / steps * axis / np.linalg.norm(axis))
            self.loop.step(encode_action(self.world.proprioception().X_WT, X_WD, kp, kr, -1.0,
                                         self.loop.config.action))

    def _ranked_grasps(self, skill: CIP, part: str, tried: set[tuple]) -> tuple[list[Candidate], dict]:
        """The reachable grasps on ``part`` as it is now, best first, without those already ``tried``.

        A skill with a learned initiation set starts from its own candidates (stored in the handle's
        frame, so they follow the part wherever it is now), ranked as its evaluation ranks them: by
        smoothed success rate over the recorded outcomes. Without one -- or once none of its grasps is
        left to try in this scene -- the part is perceived and its GPD-style candidates are ranked by the
        reachability score (manipulability × joint limits).
        """
        self._sync()
        initiation = skill.initiation
        if initiation is not None:
            obj, pt = self.world.scene.part(part)
            X_WO = self.world.link_pose(obj.name, pt.handle_link)
            home = np.asarray(self.world.robot.spec.home, dtype=float)  # the head finds its own IK branch
            reach = reachable_grasps(self.planning_scene, initiation.grasps, X_WO, q_start=home)
            by_index = {r.index: r for r in reach.reachable if ("skill", r.index) not in tried}
            rate = initiation.success_rates()
            ranked = [Candidate(by_index[i], ("skill", i), float(rate[i]))
                      for i in initiation.ranked_by_success(list(by_index))]
            if ranked:
                return ranked, reach.rejected
            # None of the skill's own grasps is (or is any longer) usable here: perceive new ones, which
            # π has not trained from -- a fallback, ranked by reachability.
        try:
            search = find_grasps(self.world, self.planning_scene, part)
        except PerceptionError as err:  # e.g. the arm hides the part from every view: nothing to rank
            return [], {"perception": str(err)}
        ranked = [Candidate(r, ("perceived", _rounded(search.grasps[r.index].features())), r.score)
                  for r in search.reachable]
        ranked = [c for c in ranked if c.key not in tried]
        return sorted(ranked, key=lambda c: -c.score), search.rejected

    def execute_step(self, step: PlanStep, seed: int) -> StepReport:
        """The step's grasps tried (:meth:`_try_grasps`), then the world re-grounded: the step succeeded
        only if its effects hold -- β can hold while the part springs back on release, or a skill's β
        may be weaker than the effect its PDDL action claims."""
        report = self._try_grasps(step, seed)
        report.conclude()
        if report.success:
            missing = self._effects_missing(step)
            report.effects_hold = not missing
            if missing:
                verb = "does" if len(missing) == 1 else "do"
                report.effects_failed(f"re-grounded after the step, {' and '.join(missing)} {verb} not hold")
        return report

    def _try_grasps(self, step: PlanStep, seed: int) -> StepReport:
        """Up to ``max_grasps`` grasps tried with the hand; each re-perceives the part first (a failed
        attempt may have moved it), so a fallback grasp is planned to where the handle is now. A grasp
        with no head plan is skipped without counting (the arm has not moved), up to ``max_candidates``."""
        report = StepReport(str(step))
        skill = _bound(self.library.get(step.skill))
        part = step.binding[skill.spec.success.object]
        self.world.activity.step, self.world.activity.part = str(step), part  # a recording's caption and camera
        tried: set[tuple] = set()
        executed, looked_from_home = 0, False
        while executed < self.config.max_grasps and len(report.attempts) < self.config.max_candidates:
            k = len(report.attempts)
            t0 = time.perf_counter()
            ranked, rejected = self._ranked_grasps(skill, part, tried)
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
                    report.failure_reason = "no_reachable_grasp"
                    report.detail = f"no reachable grasp on {part}'s handle (filters: {rejected})"
                break
            best = ranked[0]
            tried.add(best.key)
            attempt = self._attempt(skill, part, best.grasp, float(best.score), seed + k)
            report.attempts.append(attempt)
            report.planning_s += attempt.planning_s
            report.execution_s += attempt.execution_s
            if attempt.success:
                break
            if attempt.reason != "no_head_plan":
                executed += 1
                self._go_home(seed + k)  # a safe start for the next grasp: heads plan well from home
        return report

    # ---- whole runs ------------------------------------------------------------------------------
    def _state(self) -> GroundedState:
        return ground(self.domain, SceneView.from_world(self.world))

    def _effects_missing(self, step: PlanStep) -> list[str]:
        """Re-ground from the world: the step's effects (adds true, deletes false) that do not hold now."""
        spec = self.library.get(step.skill).spec.pddl
        state = self._state()
        effects = (*spec.add_atoms, *(Not(a) for a in spec.delete_atoms))
        return [str(ground_formula(e, state.objects, state.types, step.binding))
                for e in effects if not evaluate(e, state, step.binding)]

    def _away_from_home(self, tolerance: float = 0.05) -> bool:
        home = np.asarray(self.world.robot.spec.home, dtype=float)
        return bool(np.max(np.abs(self.world.arm_state()[0] - home)) > tolerance)

    def _go_home(self, seed: int = 0) -> bool:
        """The last tail's transit home from where its retreat ended; after a compliant back-off (no
        tail planned) a fresh tail is planned from wherever the arm is. Returns whether it got home."""
        if self._last_tail is None:
            self._sync()
            self._step_clear(seed)
            self._sync()  # the move off the door may have nudged it
            q_now = self.world.arm_state()[0]
            try:
                self._last_tail = plan_tail(self.planning_scene, q_now, self.profile, seed=seed)
                self._record([execute(self.loop, self._last_tail.retreat, "retreat")])
            except MotionPlanningError:  # the hand has backed off already: a transit home will do
                home = np.asarray(self.world.robot.spec.home, dtype=float)
                for attempt in range(HOME_PLAN_SEEDS):  # near the door the free space is narrow: RRT may miss
                    try:
                        path = plan_joint_path(self.planning_scene, q_now, home, self.profile, seed + attempt)
                    except MotionPlanningError:
                        continue
                    self._record([execute(self.loop, time_path(self.planning_scene, self.profile, path.waypoints),
                                          "transit")])
                    return True
                return False
        self._record([execute(self.loop, self._last_tail.transit, "transit")])
        self._last_tail = None
        return True

    def _step_clear(self, seed: int) -> None:
        """If the planning scene calls the arm's configuration colliding (a contact phase can end with
        the wrist folded against itself or the forearm against the door it opened), move it under joint
        impedance to the nearest free configuration (:meth:`PlanningScene.nearest_free`). Walking
        towards home instead dragged an opened door shut, and the door pushed the opened drawer back in."""
        q, _ = self.world.arm_state()
        if self.planning_scene.is_free(q):
            return
        q_free = self.planning_scene.nearest_free(q, seed)
        if q_free is None:
            return
        limits = self.world.robot.spec.limits
        slow = 0.25 * np.asarray(limits.velocity)
        move = time_parameterize(np.stack([q, q_free]), slow, np.asarray(limits.acceleration or limits.velocity))
        self._record([execute(self.loop, move, "recover", settle=0.1)])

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
        t0, sim0 = time.perf_counter(), self.world.time
        report = RunReport(goal_text, self.seed)
        plan = self.plan(goal)  # a goal no skill reaches raises here: nothing has moved yet
        report.plan = [str(s) for s in plan.steps]
        report.task_planning_s = plan.grounding_s + plan.planning_s
        queue, k, stopped = list(plan.steps), 0, False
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
            if plan is None:
                stopped = True
                break
            queue = list(plan.steps)
        self._go_home(self.seed)
        report.success = not stopped and evaluate(goal, self._state())
        report.failure = run_failure(report)
        report.unexpected_contacts = self._touches
        report.wall_time_s = time.perf_counter() - t0
        report.sim_time_s = self.world.time - sim0
        return report
