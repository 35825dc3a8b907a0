"""Start grasps: a fixed candidate list on a part's handle, and the first one the head can reach.

Why a small analytic list in the handle frame: a bar grasped across admits the hand's two wrist rolls,
a few approach tilts about the bar and, where the task asks for them, pitches along it; as
:class:`~cip_tamp.cip.grasps.ObjectGrasp` s in the handle
frame they are the same arms in every randomised scene, so the initiation set
(:class:`~cip_tamp.cip.initiation.GraspInitiationSet`: UCB while training, its classifier after) learns
which of them let the arm follow the part without a joint limit or a slip; the "head" ablations take
one uniformly. Reachability is checked here, lazily, with what the executor's head needs besides the
transit: grasp and pre-grasp collision-free, the motion profile's joint-limit margin inside the
limits, and the straight approach between them feasible (:func:`~cip_tamp.motion.approach_path`; at the
profile's pre-grasp distance, else at its short fallback, as the head tries them) -- the start
configuration is that approach's end, so a training start is one the executor can reach.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.cip.grasps import ObjectGrasp
from cip_tamp.cip.reachability import ReachConfig, grasp_solutions
from cip_tamp.errors import CipTampError
from cip_tamp.motion import (
    ApproachBlocked,
    PlannerProfile,
    PlanningScene,
    approach_path,
    handle_grasp,
    pregrasp_pose,
)
from cip_tamp.motion.ompl_planner import within_margin
from cip_tamp.robot import IKConfig, NoIKSolution, solve_ik
from cip_tamp.scene import Cylinder, Link

ROLLS = (0.0, math.pi)
TILTS = (-0.4, 0.0, 0.4)  # rad about the bar; larger tilts put a fingertip into the door
GraspParams = tuple[float, float, float]  # roll, tilt, pitch (rad) of motion.handle_grasp


class StartGrasp(NamedTuple):
    """A candidate the head can reach, with the configurations a training episode starts from."""
    index: int  # into the task's candidate list (pitch-major, then roll): the initiation set's arm
    params: GraspParams
    X_WG: pin.SE3
    q: np.ndarray  # arm configuration at the grasp
    q_pregrasp: np.ndarray  # on the same IK branch, backed off along the approach axis


class NoReachableGrasp(CipTampError):
    """No candidate grasp on the handle has a collision-free IK solution."""


def candidate_params(pitches: tuple[float, ...] = (0.0,)) -> list[GraspParams]:
    """Every roll × tilt at each of ``pitches`` (a task's :attr:`~cip_tamp.learning.tasks.Task.grasp_pitches`)."""
    return [(r, t, p) for p in pitches for r in ROLLS for t in TILTS]


def object_grasps(handle: Link, pitches: tuple[float, ...] = (0.0,)) -> list[ObjectGrasp]:
    """The candidates as grasps ``X_OG`` in the handle-link frame (the initiation set's arms); the width
    is the bar's thickness (its grip shape comes first, see :func:`cip_tamp.scene.handles.handle_link`)."""
    g = handle.shapes[0].geometry
    width = 2.0 * g.radius if isinstance(g, Cylinder) else float(g.size[0])
    return [ObjectGrasp(handle_grasp(pin.SE3.Identity(), *params), width) for params in candidate_params(pitches)]


def pregrasp(scene: PlanningScene, profile: PlannerProfile, X_WG: pin.SE3, q_grasp: np.ndarray,
             distance: float | None = None) -> np.ndarray:
    """The pre-grasp on the grasp's IK branch: backed off along the approach axis (``distance``, default the
    profile's), seeded from ``q_grasp``."""
    X_WP = pregrasp_pose(X_WG, profile, distance)
    return solve_ik(scene.robot, X_WP, q_grasp, config=IKConfig(restarts=1, solutions=1))[0].q


def _usable(scene: PlanningScene, q: np.ndarray, margin: float, allowed: frozenset[str]) -> bool:
    return within_margin(scene, q, margin) and not scene.colliding_pairs(q, allowed)


def start_grasp(scene: PlanningScene, profile: PlannerProfile, X_WH: pin.SE3, allowed: frozenset[str], ranked: bool,
                i: int, pitches: tuple[float, ...] = (0.0,)) -> StartGrasp | None:
    """Candidate ``i`` if the head can reach it: an IK solution (the best-ranked one for MV, else the first
    found) and its pre-grasp collision-free and the motion profile's joint-limit margin inside the
    limits (the planner refuses goals nearer), and the straight approach between them; else None."""
    margin = profile.joint_limit_margin
    params = candidate_params(pitches)[i]
    X_WG = handle_grasp(X_WH, *params)
    try:
        sols = grasp_solutions(scene, X_WG, ReachConfig(rank=ranked))  # the executor's IK for its candidates
    except NoIKSolution:
        return None
    for distance in profile.approach.pre_grasp_distances:  # as the head tries them: the short one last
        for sol in sols:
            if not _usable(scene, sol.q, margin, allowed):
                continue
            try:
                q_pre = pregrasp(scene, profile, X_WG, sol.q, distance)
            except NoIKSolution:
                continue
            if not _usable(scene, q_pre, margin, frozenset()):
                continue
            try:
                line = approach_path(scene, q_pre, X_WG, profile, allowed, distance=distance)
            except ApproachBlocked:
                continue
            return StartGrasp(i, params, X_WG, line[-1], q_pre)
    return None


def choose_reachable(choose: Callable[[list[int]], int], reachable: Callable[[int], StartGrasp | None],
                     arms: int) -> StartGrasp:
    """Ask ``choose`` (UCB, greedy or uniform) among the arms not yet found unreachable until one is.

    Why lazily: IK dominates a reset and the first choice is usually reachable; the result is the
    choice ``choose`` would make among the reachable arms alone."""
    available = list(range(arms))
    while available:
        i = choose(available)
        found = reachable(i)
        if found is not None:
            return found
        available.remove(i)
    raise NoReachableGrasp(f"no reachable grasp among {arms} candidates on the handle")
