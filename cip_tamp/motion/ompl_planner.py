"""Joint-space planning with OMPL: validate the query, plan, simplify -- deterministic by seed.

Why this shape: a bad start or goal is caught before OMPL runs (a colliding goal would otherwise burn
the whole time limit); motions are checked by :class:`_MotionValidator` in one batched call per edge
at a resolution bounded in metres; OMPL's RNG is seeded before any planner object exists, and the
simplifier runs a fixed number of steps (not a time budget), so one seed gives one path. OMPL objects
live only inside :func:`plan_joint_path` (module-level ones leak at exit under nanobind).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from cip_tamp.motion.errors import (
    GoalInCollision,
    OutsideJointLimits,
    PlanningEvidence,
    PlanningTimeout,
    StartInCollision,
)
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.profile import PlannerProfile
from cip_tamp.motion.resolution import bisection_order, motion_steps


@dataclass(frozen=True)
class JointPath:
    """A collision-free polyline in joint space, with how it was found."""

    waypoints: np.ndarray  # (n, dof), first = start, last = goal
    status: str  # "direct" (straight line was free) or OMPL's status string
    planning_time_s: float
    seed: int
    checks: int  # collision checks spent on this query

    @property
    def length(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)))


def motion_is_free(scene: PlanningScene, q1: np.ndarray, q2: np.ndarray) -> bool:
    """Is the straight joint-space segment q1 → q2 free (q1 assumed checked)?"""
    n = motion_steps(q1, q2, scene.lever_arms, scene.config.max_motion_between_checks)
    fractions = bisection_order(n)[:, None]
    return not scene.checker.any_in_collision(q1 + (q2 - q1) * fractions)


def within_margin(scene: PlanningScene, q: np.ndarray, margin: float) -> bool:
    """Is ``q`` at least ``margin`` rad inside every joint limit?"""
    return bool(np.all(q >= scene.robot.lower + margin) and np.all(q <= scene.robot.upper - margin))


def _vector(state, dof: int) -> np.ndarray:
    return np.array([state[i] for i in range(dof)])


class _MotionValidator(ob.MotionValidator):
    """Edges checked by :func:`motion_is_free`, each answer kept for the query: the simplifier asks
    again about edges it has tried (about half its calls on the benchmark), and the scene does not
    change while one query is planned."""

    def __init__(self, si: ob.SpaceInformation, scene: PlanningScene) -> None:
        super().__init__(si)
        self._scene, self._dof = scene, scene.robot.spec.dof
        self._answers: dict[tuple[bytes, bytes], bool] = {}

    def checkMotion(self, s1, s2) -> bool:
        q1, q2 = _vector(s1, self._dof), _vector(s2, self._dof)
        key = (q1.tobytes(), q2.tobytes())
        free = self._answers.get(key)
        if free is None:
            free = self._answers[key] = motion_is_free(self._scene, q1, q2)
        return free


def _planner(profile: PlannerProfile, si: ob.SpaceInformation):
    planner = getattr(og, profile.algorithm)(si)
    if profile.range > 0 and hasattr(planner, "setRange"):
        planner.setRange(profile.range)
    return planner


def seed_ompl(seed: int) -> None:
    """Seed OMPL's global RNG (it logs an error when re-seeding, yet does re-seed: verified), then keep
    its per-query info lines off the console."""
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed + 1)  # OMPL rejects 0
    ou.setLogLevel(ou.LOG_WARN)


def validate_endpoints(scene: PlanningScene, q_start: np.ndarray, q_goal: np.ndarray, margin: float, seed: int,
                       t0: float) -> None:
    """Raise at once if the start is out of limits, the goal within ``margin`` of one, or either collides.

    The start may sit near a limit (it is where the robot is); paths then only move away from it."""
    for q, check, error, m in ((q_start, "start", StartInCollision, 0.0), (q_goal, "goal", GoalInCollision, margin)):
        if not within_margin(scene, q, m - 1e-9):
            evidence = PlanningEvidence(q_start, q_goal, f"{check} limits", "not run", time.perf_counter() - t0, seed)
            raise OutsideJointLimits(evidence, f"{check}, margin {m:.2f} rad")
        if scene.checker.in_collision(q):
            pairs = tuple(scene.checker.colliding_pairs(q))
            raise error(PlanningEvidence(q_start, q_goal, check, "not run", time.perf_counter() - t0, seed, pairs))


def plan_joint_path(scene: PlanningScene, q_start: np.ndarray, q_goal: np.ndarray, profile: PlannerProfile,
                    seed: int = 0) -> JointPath:
    """A collision-free path q_start → q_goal, or a typed :class:`MotionPlanningError`."""
    t0, checks0 = time.perf_counter(), scene.checker.checks
    q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    margin = profile.joint_limit_margin
    validate_endpoints(scene, q_start, q_goal, margin, seed, t0)
    if profile.try_direct and motion_is_free(scene, q_start, q_goal):
        return JointPath(np.stack([q_start, q_goal]), "direct", time.perf_counter() - t0, seed,
                         scene.checker.checks - checks0)
    seed_ompl(seed)
    dof = scene.robot.spec.dof
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    low = np.minimum(scene.robot.lower + margin, q_start)  # a start near a limit stays inside the bounds
    high = np.maximum(scene.robot.upper - margin, q_start)
    for i in range(dof):
        bounds.setLow(i, float(low[i]))
        bounds.setHigh(i, float(high[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    checker = scene.checker
    setup.setStateValidityChecker(lambda s: not checker.in_collision(_vector(s, dof)))
    si = setup.getSpaceInformation()
    si.setMotionValidator(_MotionValidator(si, scene))
    start, goal = space.allocState(), space.allocState()
    for i in range(dof):
        start[i], goal[i] = float(q_start[i]), float(q_goal[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(_planner(profile, si))
    status = str(setup.solve(profile.time_limit))
    if not setup.haveExactSolutionPath():
        evidence = PlanningEvidence(q_start, q_goal, "planner", status, time.perf_counter() - t0, seed)
        raise PlanningTimeout(evidence, f"{profile.algorithm}, {profile.time_limit} s")
    path = setup.getSolutionPath()
    if profile.simplify:
        simplifier = og.PathSimplifier(si)
        simplifier.reduceVertices(path, profile.simplify_steps)
        simplifier.partialShortcutPath(path, profile.simplify_steps)
        simplifier.reduceVertices(path, profile.simplify_steps)
    waypoints = np.array([_vector(s, dof) for s in path.getStates()])
    return JointPath(waypoints, status, time.perf_counter() - t0, seed, scene.checker.checks - checks0)
