"""Which grasp a step tries next: the skill's own grasps by success rate, else perceived ones by reach.

Why its own module: ranking reads the part's pose and perceives it, but moves nothing; the executor
only asks for the next best grasp not yet tried.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cip_tamp.cip.grasp_search import find_grasps
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.reachability import ReachableGrasp, ReachConfig, grasp_solutions, reachable_grasps
from cip_tamp.motion import ApproachBlocked, PlannerProfile, PlanningScene, approach_path, pregrasp_pose
from cip_tamp.perception import PerceptionError
from cip_tamp.robot import IKConfig, NoIKSolution, solve_ik
from cip_tamp.world import World

BRANCHES = ReachConfig(rank=False)  # a grasp's IK branches, as the executor's ranking tries them


class Candidate(NamedTuple):
    grasp: ReachableGrasp
    key: tuple  # identifies the grasp across re-perceptions (so a fallback never retries it)
    score: float  # smoothed success rate of a skill's own grasp, or the reachability score


def _rounded(features: np.ndarray) -> tuple:
    """A perceived grasp's identity: its object-frame features at 1 cm / 0.1 resolution."""
    return tuple(np.round(np.asarray(features) / np.r_[np.full(3, 0.01), np.full(6, 0.1), 0.01]).astype(int))


def ranked_grasps(world: World, scene: PlanningScene, skill: CIP, part: str,
                  tried: set[tuple]) -> tuple[list[Candidate], dict]:
    """The reachable grasps on ``part`` as it is now, best first, without those already ``tried``.

    A skill with a learned initiation set starts from its own candidates (stored in the handle's
    frame, so they follow the part wherever it is now), ranked as its evaluation ranks them: by
    smoothed success rate over the recorded outcomes. Without one -- or once none of its grasps is
    left to try in this scene -- the part is perceived and its GPD-style candidates are ranked by the
    reachability score (manipulability × joint limits).
    """
    initiation = skill.initiation
    if initiation is not None:
        obj, pt = world.scene.part(part)
        X_WO = world.link_pose(obj.name, pt.handle_link)
        home = np.asarray(world.robot.spec.home, dtype=float)  # the head finds its own IK branch
        handle = frozenset({f"{obj.name}/{pt.handle_link}"})  # touched as the head and training allow
        reach = reachable_grasps(scene, initiation.grasps, X_WO, q_start=home, allowed=handle)
        by_index = {r.index: r for r in reach.reachable if ("skill", r.index) not in tried}
        rate = initiation.success_rates()
        ranked = [Candidate(by_index[i], ("skill", i), float(rate[i]))
                  for i in initiation.ranked_by_success(list(by_index))]
        if ranked:
            return ranked, reach.rejected
        # None of the skill's own grasps is (or is any longer) usable here: perceive new ones, which
        # π has not trained from -- a fallback, ranked by reachability.
    try:
        search = find_grasps(world, scene, part)
    except PerceptionError as err:  # e.g. the arm hides the part from every view: nothing to rank
        return [], {"perception": str(err)}
    ranked = [Candidate(r, ("perceived", _rounded(search.grasps[r.index].features())), r.score)
              for r in search.reachable]
    ranked = [c for c in ranked if c.key not in tried]
    return sorted(ranked, key=lambda c: -c.score), search.rejected


def approach_free(scene: PlanningScene, profile: PlannerProfile, skill: CIP, part: str) -> bool:
    """Whether one of the skill's own grasps on ``part``, posed as in ``scene``, has a free grasp
    configuration, a free pre-grasp and a free straight approach: what a head needs near the part (the
    transit aside). Best grasps first, until one passes. A grasp configuration is free as the executor's
    ranking takes it (:func:`~cip_tamp.cip.reachability.reachable_grasps`: its several IK branches, the
    handle touched): the first branch alone, the fingers on a drawer's front, counted a drawer the
    executor then opened blocked whatever came before it (kitchen_stacked scene 0). A skill without its
    own grasps counts as free (its grasps are perceived at the step)."""
    initiation = skill.initiation
    if initiation is None:
        return True
    obj, pt = scene.scene.part(part)
    X_WO, allowed = scene.link_pose(obj.name, pt.handle_link), frozenset({f"{obj.name}/{pt.handle_link}"})
    home = np.asarray(scene.robot.spec.home, dtype=float)
    for i in initiation.ranked_by_success(list(range(len(initiation.grasps)))):
        X_WG = initiation.grasps[i].in_world(X_WO)
        try:
            solutions = grasp_solutions(scene, X_WG, BRANCHES, home)
        except NoIKSolution:
            continue
        for q in (s.q for s in solutions if not scene.colliding_pairs(s.q, allowed)):
            try:
                q_pre = solve_ik(scene.robot, pregrasp_pose(X_WG, profile), q, config=IKConfig(restarts=1))[0].q
                if scene.is_free(q_pre):
                    approach_path(scene, q_pre, X_WG, profile, allowed)
                    return True
            except (NoIKSolution, ApproachBlocked):
                continue
    return False
