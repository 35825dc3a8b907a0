"""The one planning path across a task's skills: head, retreat, the transit on, and the ways out.

Why a small stateful object: a skill's tail and the next skill's head are one stitched motion -- the
head's transit starts where the retreat was planned to end, not where the tracker happens to be -- so
the planner remembers the last retreat until a head or a transit home leaves from it. The transit home
is planned only when the arm is sent home (after the last skill, or to recover), never for every tail
where the next head would throw it away. Every method returns trajectories or raises a typed
:class:`~cip_tamp.motion.errors.MotionPlanningError`; nothing here runs a motion or reads a simulator.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import product

import numpy as np
import pinocchio as pin

from cip_tamp.motion.approach import HeadPlan, approach_axis, cartesian_line, plan_head, time_path
from cip_tamp.motion.errors import ApproachBlocked, MotionPlanningError, PlanningEvidence
from cip_tamp.motion.ompl_planner import plan_joint_path
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.profile import PlannerProfile
from cip_tamp.motion.timing import Trajectory, time_parameterize

HOME_PLAN_SEEDS = 3  # planner seeds tried for a transit home: near an opened door free space is narrow
PARK_SEED = 0  # one seed for the search around home: every transit home of a scene state ends at the same place
STITCH_TOLERANCE = 0.05  # rad: the arm this close to a retreat's planned end moves on from that end
# Turns (rotation vectors in the gripper frame, rad) a retreat may make while backing off, tried in this
# order when the straight one is blocked: about x, the bar it let go of (as the heads' grasps turn about
# it), then about y, the axis the fingers close along -- either way the bar stays between the open fingers
RETREAT_TURNS = ((0.0, 0.0, 0.0), (-0.25, 0.0, 0.0), (0.25, 0.0, 0.0), (-0.5, 0.0, 0.0), (0.5, 0.0, 0.0),
                 (0.0, -0.25, 0.0), (0.0, 0.25, 0.0), (0.0, -0.5, 0.0), (0.0, 0.5, 0.0))


@dataclass(frozen=True)
class Retreat:
    """The tail's motion: the open hand backed off along the approach axis from where it let go."""

    trajectory: Trajectory
    q_end: np.ndarray
    seed: int  # the tail's seed: the transit home from here is planned with it


def plan_retreat(scene: PlanningScene, q_grasp: np.ndarray, profile: PlannerProfile,
                 allowed_contact: frozenset[str] = frozenset(), seed: int = 0) -> Retreat:
    """The straight retreat from the (opened) grasp; ``allowed_contact`` names scene links the fingers
    may still touch while leaving, but not at its end: the next head or the transit home starts there.
    Raises :class:`~cip_tamp.motion.errors.ApproachBlocked` (the straight line's) if no turn of
    :data:`RETREAT_TURNS` works at any of the profile's ``retreat_distances`` either.

    Why turns: a skill often leaves a joint near its limit (the door's swing turns the wrist there, a
    drawer pulled out of a low cabinet folds the elbow), where backing off with the hand's orientation
    fixed would drive that joint into the limit margin; pitching the hand lets the wrist take the motion.
    Why shorter ones last: the retreat need only clear the handle (its end is checked free, the transit
    leaves from there); the full distance is the predictable way out, not a requirement."""
    q_grasp = np.asarray(q_grasp, dtype=float)
    evidence = PlanningEvidence(q_grasp, None, "retreat", "not run", 0.0, seed)
    X_WG, failure = scene.robot.forward_kinematics(q_grasp), None
    for distance, turn in product(profile.approach.retreat_distances, RETREAT_TURNS):
        try:
            line = cartesian_line(scene, q_grasp, X_WG, -distance * approach_axis(profile), profile, allowed_contact,
                                  evidence, turn)
        except ApproachBlocked as err:
            failure = failure or err
            continue
        if scene.is_free(line[-1]):
            return Retreat(time_path(scene, profile, line), line[-1], seed)
        pairs = tuple(scene.checker.colliding_pairs(line[-1]))
        failure = failure or ApproachBlocked(replace(evidence, colliding_pairs=pairs), "the retreat ends in contact")
    raise failure


def home_configuration(scene: PlanningScene) -> np.ndarray:
    """Where a transit home ends: home, or if a part stands in it (a neighbouring cabinet's door opened
    into the hand's home posture) the free configuration nearest it (:meth:`PlanningScene.nearest_free`),
    the arm parked beside the door -- what a user sending the arm home expects rather than no motion at
    all. Home itself is returned when nothing free is near: the planner then refuses it with its evidence."""
    home = np.asarray(scene.robot.spec.home, dtype=float)
    if scene.is_free(home):
        return home
    park = scene.nearest_free(home, PARK_SEED, moved_along=False)  # planned to, not moved straight to
    return home if park is None else park


def plan_home(scene: PlanningScene, q_start: np.ndarray, profile: PlannerProfile, seed: int = 0,
              tries: int = HOME_PLAN_SEEDS) -> Trajectory:
    """A timed transit to :func:`home_configuration`, trying ``tries`` planner seeds from ``seed`` (RRT
    may miss a narrow passage); the last failure is raised."""
    home = home_configuration(scene)
    failure: MotionPlanningError | None = None
    for k in range(tries):
        try:
            return time_path(scene, profile, plan_joint_path(scene, q_start, home, profile, seed + k).waypoints)
        except MotionPlanningError as err:
            failure = err
    assert failure is not None
    raise failure


def plan_clear(scene: PlanningScene, q: np.ndarray, seed: int, speed: float = 0.25) -> Trajectory | None:
    """A slow straight move to the nearest free configuration (:meth:`PlanningScene.nearest_free`) if
    ``q`` collides in the planning scene (a contact phase can end with the wrist folded against itself
    or the forearm against the door it opened); None if ``q`` is free or nothing free is near."""
    if scene.is_free(q):
        return None
    q_free = scene.nearest_free(q, seed)
    if q_free is None:
        return None
    limits = scene.robot.spec.limits
    return time_parameterize(np.stack([q, q_free]), speed * np.asarray(limits.velocity),
                             np.asarray(limits.acceleration or limits.velocity))


class ArmMotions:
    """Plans the arm's motions between skills, remembering the last retreat (see the module's why)."""

    def __init__(self, scene: PlanningScene, profile: PlannerProfile) -> None:
        self.scene, self.profile = scene, profile
        self.last_retreat: Retreat | None = None

    def _at_retreat_end(self, q_now: np.ndarray) -> Retreat | None:
        """The last retreat if the arm is at its planned end (the tracker ends within mm of it)."""
        r = self.last_retreat
        return r if r is not None and np.max(np.abs(np.asarray(q_now) - r.q_end)) < STITCH_TOLERANCE else None

    def head(self, q_now: np.ndarray, X_WG: pin.SE3 | Sequence[pin.SE3], allowed_contact: frozenset[str] = frozenset(),
             seed: int = 0, q_grasp: np.ndarray | None = None) -> HeadPlan:
        """:func:`plan_head` from the last retreat's end (the stitched transit) or from ``q_now``; the
        arm leaves the retreat along it. A failure keeps the retreat (the arm has not moved)."""
        retreat = self._at_retreat_end(q_now)
        start = np.asarray(q_now, dtype=float) if retreat is None else retreat.q_end
        head = plan_head(self.scene, start, X_WG, self.profile, allowed_contact, seed, q_grasp)
        self.last_retreat = None
        return head

    def retreat(self, q_now: np.ndarray, allowed_contact: frozenset[str] = frozenset(), seed: int = 0) -> Trajectory:
        """The tail's planned retreat from ``q_now``; on failure no retreat is remembered (the arm will
        leave some other way, e.g. backed off compliantly)."""
        self.last_retreat = None
        self.last_retreat = plan_retreat(self.scene, q_now, self.profile, allowed_contact, seed)
        return self.last_retreat.trajectory

    def home(self, q_now: np.ndarray, seed: int = 0) -> Trajectory:
        """The transit home from the last retreat's end (with its tail's seed) or from ``q_now``."""
        retreat = self._at_retreat_end(q_now)
        start, seed = (np.asarray(q_now, dtype=float), seed) if retreat is None else (retreat.q_end, retreat.seed)
        transit = plan_home(self.scene, start, self.profile, seed)
        self.last_retreat = None
        return transit
