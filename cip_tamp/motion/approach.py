"""Head of a skill: transit to a pre-grasp, then a straight approach; the straight line a retreat reuses.

Why straight lines near the object: the last centimetres before a grasp (and the first after
release) must move along the approach axis, or the fingers sweep into the handle; a sampling planner
gives no such guarantee, so those stretches are IK along a Cartesian line, checked like any motion.
The tail (retreat, then on into the next head or home) is planned by :mod:`cip_tamp.motion.chain`.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from cip_tamp.motion.errors import (
    ApproachBlocked,
    GoalInCollision,
    GoalUnreachable,
    MotionPlanningError,
    PlanningEvidence,
)
from cip_tamp.motion.ompl_planner import JointPath, plan_joint_path, within_margin
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.profile import PlannerProfile
from cip_tamp.motion.resolution import motion_steps
from cip_tamp.motion.timing import Trajectory, time_parameterize
from cip_tamp.robot import IKConfig, IKSolution, NoIKSolution, RobotModel, solve_ik


@dataclass(frozen=True)
class HeadPlan:
    """Transit from the current configuration to the pre-grasp, then the straight approach to the grasp."""

    transit: Trajectory
    approach: Trajectory
    path: JointPath
    q_pregrasp: np.ndarray
    q_grasp: np.ndarray
    X_WG: pin.SE3  # the grasp (of the candidates) that was planned to

    def segments(self) -> tuple[tuple[str, Trajectory], ...]:
        """The trajectories to run, named by phase: transit (free space), then approach (may touch)."""
        return ("transit", self.transit), ("approach", self.approach)


def handle_grasp(X_WH: pin.SE3, roll: float = 0.0, tilt: float = 0.0, pitch: float = 0.0) -> pin.SE3:
    """A grasp on a handle (frame of :mod:`cip_tamp.scene.handles`: bar along z, surface at +x): the
    approach axis (TCP z) points into the surface and the fingers close across the bar; ``tilt`` turns
    the approach about the bar (a horizontal approach to a horizontal bar sits at the Panda's wrist
    limits), ``pitch`` turns it about the closing axis towards the bar's -z end (a vertical bar is then
    met from above, where the Panda's wrist has room), ``roll`` turns the hand about the approach axis
    (π gives the mirrored wrist)."""
    R_HG = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    return (X_WH * pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, tilt), np.zeros(3)) * pin.SE3(R_HG, np.zeros(3))
            * pin.SE3(pin.utils.rpyToMatrix(0.0, -pitch, 0.0), np.zeros(3))
            * pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, roll), np.zeros(3)))


def time_path(scene: PlanningScene, profile: PlannerProfile, waypoints: np.ndarray) -> Trajectory:
    """Joint waypoints timed at the profile's fractions of the robot's velocity and acceleration limits."""
    limits = scene.robot.spec.limits
    acc = np.asarray(limits.acceleration or limits.velocity) * profile.timing.acceleration_scale
    return time_parameterize(waypoints, np.asarray(limits.velocity) * profile.timing.velocity_scale, acc)


def approach_axis(profile: PlannerProfile) -> np.ndarray:
    """The profile's approach axis in the TCP frame, unit length (a retreat backs off along it)."""
    a = np.asarray(profile.approach.approach_axis, dtype=float)
    return a / np.linalg.norm(a)


def pregrasp_pose(X_WG: pin.SE3, profile: PlannerProfile, distance: float | None = None) -> pin.SE3:
    """The grasp backed off along its approach axis by ``distance`` (default: the profile's pre-grasp distance)."""
    d = profile.approach.pre_grasp_distance if distance is None else distance
    return X_WG * pin.SE3(np.eye(3), -d * approach_axis(profile))


def _inside(robot: RobotModel, margin: float, q_start: np.ndarray) -> RobotModel:
    """The same model with its joint box shrunk by ``margin``: IK clips to it and samples restarts in
    it, so every solution keeps the margin (a shallow copy: kinematics shared). The box still holds
    ``q_start``: a skill may stop the arm inside the margin (the door's swing turns the wrist to it),
    and a retreat from there must not fail at its first point -- it only moves no deeper."""
    inner = copy.copy(robot)
    inner.lower = np.minimum(robot.lower + margin, q_start)
    inner.upper = np.maximum(robot.upper - margin, q_start)
    return inner


def _blocked(evidence: PlanningEvidence, t0: float, detail: str, pairs: tuple = ()) -> ApproachBlocked:
    return ApproachBlocked(replace(evidence, elapsed_s=time.perf_counter() - t0, colliding_pairs=pairs), detail)


def cartesian_line(scene: PlanningScene, q0: np.ndarray, X_WG0: pin.SE3, offset_G: np.ndarray,
                    profile: PlannerProfile, allowed: frozenset[str], evidence: PlanningEvidence,
                    turn_G: Sequence[float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Joint waypoints moving the TCP from ``X_WG0`` by ``offset_G`` (gripper frame) in a straight line,
    turning it on the way by the rotation vector ``turn_G`` (gripper frame, rad; about x, the bar the
    fingers held, or y, the axis they close along, the bar stays between them).

    Each IK point is seeded from the last; a jump or a collision (outside ``allowed`` scene links) on
    the densely interpolated joint motion raises :class:`ApproachBlocked`.
    """
    t0, cfg = time.perf_counter(), profile.approach
    n = max(1, int(np.ceil(np.linalg.norm(offset_G) / cfg.cartesian_step)))
    ik, robot = IKConfig(restarts=1, solutions=1), _inside(scene.robot, profile.joint_limit_margin, q0)
    waypoints, q, turn = [q0], q0, np.asarray(turn_G, dtype=float)
    for k in range(1, n + 1):
        X_WG = X_WG0 * pin.SE3(pin.exp3(turn * k / n), offset_G * k / n)
        try:
            q_next = solve_ik(robot, X_WG, q, config=ik)[0].q
        except NoIKSolution:
            raise _blocked(evidence, t0, f"IK failed {k}/{n} along the line") from None
        if np.max(np.abs(q_next - q)) > cfg.max_joint_step:
            raise _blocked(evidence, t0, f"joint jump of {np.max(np.abs(q_next - q)):.2f} rad along the line")
        steps = motion_steps(q, q_next, scene.lever_arms, scene.config.max_motion_between_checks)
        states = q + (np.arange(1, steps + 1) / steps)[:, None] * (q_next - q)
        if scene.checker.any_in_collision(states):  # rare: only then look at which pairs, and allow some
            for state in states:
                pairs = scene.colliding_pairs(state, allowed)
                if pairs:
                    raise _blocked(evidence, t0, f"collision {k}/{n} along the line", tuple(pairs))
        waypoints.append(q_next)
        q = q_next
    return np.array(waypoints)


def approach_path(scene: PlanningScene, q_pregrasp: np.ndarray, X_WG: pin.SE3, profile: PlannerProfile,
                  allowed_contact: frozenset[str] = frozenset(), evidence: PlanningEvidence | None = None,
                  distance: float | None = None) -> np.ndarray:
    """The head's straight approach from the pre-grasp configuration (``distance`` back, default the
    profile's) to grasp ``X_WG``, as joint waypoints (the last is the grasp configuration the head ends
    in); raises :class:`ApproachBlocked` carrying ``evidence`` (by default: this call's inputs).

    Why public: training starts must be grasps the executor's head can reach the same way."""
    q_pregrasp = np.asarray(q_pregrasp, dtype=float)
    d = profile.approach.pre_grasp_distance if distance is None else distance
    if evidence is None:
        evidence = PlanningEvidence(q_pregrasp, X_WG, "approach", "not run", 0.0, 0)
    return cartesian_line(scene, q_pregrasp, pregrasp_pose(X_WG, profile, d), d * approach_axis(profile), profile,
                          allowed_contact, evidence)


def _ik_candidates(scene: PlanningScene, targets: Sequence[pin.SE3], q_seed: np.ndarray, profile: PlannerProfile,
                   seed: int, evidence, prefer: np.ndarray | None = None) -> Iterator[tuple[int, IKSolution]]:
    """(target index, solution), cheapest first: every target's solution nearest ``prefer`` (a grasp
    configuration chosen beforehand, e.g. by a reachability ranking: its IK branch), nearest
    ``q_seed``, then nearest home (the arm's natural posture: a seed near an object often yields an arm folded into
    it; both on a budget of ``ik_seeded_iterations``, which a nearby solution needs far less than), then
    up to ``ik_attempts`` ranked ones per target from random restarts -- each stage only if
    nothing earlier was usable. Solutions within the joint-limit margin are skipped (IK clipped to the
    shrunk box converges far less often than IK filtered afterwards). IK is deterministic, so a stage
    repeating an earlier one's (start, settings, target) -- the home stage of a head from home --
    reuses its answer instead of descending again (a failing descent costs its whole budget)."""
    margin, tried, best = profile.joint_limit_margin, [], None
    home = np.asarray(scene.robot.spec.home, dtype=float)
    single = IKConfig(restarts=1, solutions=1, seed=seed, max_iterations=profile.ik_seeded_iterations)
    stages = [(prefer, single)] if prefer is not None else []
    stages += [(q_seed, single), (home, single),
              (q_seed, IKConfig(restarts=profile.ik_restarts, solutions=profile.ik_attempts, seed=seed + 1))]
    answers: dict[tuple[bytes, IKConfig, int], list[IKSolution] | NoIKSolution] = {}
    for start, cfg in stages:
        for i, X_WT in enumerate(targets):
            key = (np.asarray(start, dtype=float).tobytes(), cfg, i)
            if key not in answers:
                try:
                    answers[key] = solve_ik(scene.robot, X_WT, start, config=cfg)
                except NoIKSolution as err:
                    answers[key] = err
            solutions = answers[key]
            if isinstance(solutions, NoIKSolution):
                best = solutions
                continue
            for sol in solutions:
                if within_margin(scene, sol.q, margin) and all(np.max(np.abs(sol.q - q)) > 1e-3 for q in tried):
                    tried.append(sol.q)
                    yield i, sol
    if not tried:
        detail = str(best) if best else f"every IK solution is within {margin} rad of a joint limit"
        raise GoalUnreachable(evidence("ik"), detail)


def plan_head(scene: PlanningScene, q_current: np.ndarray, X_WG: pin.SE3 | Sequence[pin.SE3], profile: PlannerProfile,
              allowed_contact: frozenset[str] = frozenset(), seed: int = 0,
              q_grasp: np.ndarray | None = None) -> HeadPlan:
    """Plan current → pre-grasp (backed off along the approach axis) → straight approach to the grasp.

    ``X_WG`` is one grasp or a list of candidates (e.g. wrist rolls and tilts); IK solutions of their
    pre-grasps are tried in turn and the last failure is raised if none works. ``allowed_contact``
    names scene links (``object/link``) the approach may touch (e.g. the handle). ``q_grasp``, if
    given, is tried first as the grasp's IK branch (the configuration a skill was trained to start from).
    Only if no pre-grasp at the profile's distance works are they tried at its short fallback (a handle
    facing away from the arm); the first distance's failure is the one raised.
    """
    failure: MotionPlanningError | None = None
    for distance in profile.approach.pre_grasp_distances:
        try:
            return _plan_head_at(scene, q_current, X_WG, profile, allowed_contact, seed, q_grasp, distance)
        except MotionPlanningError as err:
            failure = failure or err
    assert failure is not None
    raise failure


def _plan_head_at(scene: PlanningScene, q_current: np.ndarray, X_WG: pin.SE3 | Sequence[pin.SE3],
                  profile: PlannerProfile, allowed_contact: frozenset[str], seed: int, q_grasp: np.ndarray | None,
                  distance: float) -> HeadPlan:
    """:func:`plan_head` with the pre-grasps ``distance`` back."""
    t0 = time.perf_counter()
    q_current = np.asarray(q_current, dtype=float)
    grasps = [X_WG] if isinstance(X_WG, pin.SE3) else list(X_WG)
    pregrasps = [pregrasp_pose(X, profile, distance) for X in grasps]

    def evidence(check: str, status: str = "not run", pairs: tuple = ()) -> PlanningEvidence:
        return PlanningEvidence(q_current, X_WG, check, status, time.perf_counter() - t0, seed, pairs)

    failure: MotionPlanningError | None = None
    prefer = None if q_grasp is None else np.asarray(q_grasp, dtype=float)
    for i, sol in _ik_candidates(scene, pregrasps, q_current, profile, seed, evidence, prefer):
        if scene.checker.in_collision(sol.q):
            failure = GoalInCollision(evidence("goal", pairs=tuple(scene.checker.colliding_pairs(sol.q))), "pre-grasp")
            continue
        try:
            line = approach_path(scene, sol.q, grasps[i], profile, allowed_contact, evidence("approach"), distance)
            path = plan_joint_path(scene, q_current, sol.q, profile, seed)
        except (ApproachBlocked, GoalInCollision) as err:  # this IK branch is unusable: try the next
            failure = err
            continue
        return HeadPlan(time_path(scene, profile, path.waypoints), time_path(scene, profile, line), path, sol.q, line[-1],
                        grasps[i])
    assert failure is not None
    raise failure
