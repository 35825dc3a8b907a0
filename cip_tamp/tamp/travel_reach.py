"""Whether the arm can follow a part's handle as far as a skill's β needs it, checked before any motion.

Why: a part the hand can grasp but not follow (a door turning out of the arm's reach as it opens) cost
every grasp's head, π until it stuck, and a replan doing the same -- 20 s or more -- before the run
failed with a reason (``no_head_plan``) that said nothing of reach. The check is IK alone, on the
skill's own grasps held rigidly in the handle's frame, at fractions of travel from where the part
starts to the nearest fraction β accepts. No collisions: other parts will have moved by then, and a
grasp no IK reaches (in 8 descents per pose) is not reached whatever the planner does. A skill without
its own grasps is not checked (its grasps are perceived at the step). The same following, with the arm
checked against the other parts as earlier steps leave them (:func:`follows_free`,
:func:`planned_positions`), tells the step order which steps an opened part would block.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from cip_tamp.cip.grasps import ObjectGrasp
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.reachability import ReachConfig
from cip_tamp.motion import PlanningScene
from cip_tamp.robot import NoIKSolution, solve_ik
from cip_tamp.scene.conditions import JointFraction, travel_fraction

FRACTION_STEP = 0.25  # at most this far apart (fraction of travel) along the way: the wrist may run out mid-way
IK = ReachConfig(solutions=1).ik  # the grasp ranking's descents, one solution: reached or not


@dataclass(frozen=True)
class ReachGap:
    """No grasp of the skill follows ``part``'s handle to ``fraction``; the furthest any got is ``reached``
    (None: not even where the part starts)."""

    part: str
    fraction: float
    reached: float | None
    grasps: int

    def __str__(self) -> str:
        furthest = "none reaches it where it starts" if self.reached is None else f"the furthest: {self.reached:.2f}"
        return (f"the arm cannot follow {self.part}'s handle to {self.fraction:.2f} of its travel with any of "
                f"the skill's {self.grasps} grasps ({furthest})")


def target_fraction(start: float, beta: JointFraction) -> float:
    """The fraction nearest ``start`` that β accepts: where the skill must take the part."""
    low = 0.0 if beta.at_least is None else beta.at_least
    high = 1.0 if beta.at_most is None else beta.at_most
    return float(np.clip(start, low, high))


def _fractions(start: float, target: float) -> np.ndarray:
    n = max(1, int(np.ceil(abs(target - start) / FRACTION_STEP)))
    return np.linspace(start, target, n + 1)


def _followed(scene: PlanningScene, grasp: ObjectGrasp, poses: list, q: np.ndarray,
              free: Callable[[int, np.ndarray], bool] | None = None) -> int:
    """How many of the handle ``poses`` the grasp is reached at in turn, each IK seeded from the last
    (and each configuration ``free`` there, if given)."""
    for k, X_WH in enumerate(poses):
        try:
            q = solve_ik(scene.robot, grasp.in_world(X_WH), q, config=IK, rank=False)[0].q
        except NoIKSolution:
            return k
        if free is not None and not free(k, q):
            return k
    return len(poses)


def scene_fraction(scene: PlanningScene, part: str) -> float:
    """``part``'s fraction of travel at the planning scene's joint positions."""
    obj, pt = scene.scene.part(part)
    return float(travel_fraction(scene.joint_positions[obj.name][pt.joint], pt.closed, pt.open))


def _travel(scene: PlanningScene, skill: CIP, part: str, start: float) -> tuple[np.ndarray, list, list]:
    """Fractions from ``start`` to the nearest one β accepts, the part's joint and handle pose at each."""
    obj, pt = scene.scene.part(part)
    fractions = _fractions(start, target_fraction(start, skill.spec.success.joint))
    joints = [pt.closed + f * (pt.open - pt.closed) for f in fractions]
    positions = dict(scene.joint_positions[obj.name])
    return fractions, joints, [obj.link_poses({**positions, pt.joint: q})[pt.handle_link] for q in joints]


def follows_free(scene: PlanningScene, skill: CIP, part: str) -> bool:
    """Whether a grasp of the skill follows ``part`` from where it is in ``scene`` to β's nearest fraction
    (IK as :func:`reach_gap`) with the arm touching nothing but the part, the part posed at each fraction
    and the other parts as in ``scene`` (then the part is put back). Why: an opened neighbour in the arm's
    way as it pulls left π stuck with every grasp. True for a skill without its own grasps."""
    initiation = skill.initiation
    if initiation is None or not initiation.grasps:
        return True
    obj, pt = scene.scene.part(part)
    _, joints, poses = _travel(scene, skill, part, scene_fraction(scene, part))
    allowed = frozenset({f"{obj.name}/{pt.handle_link}", f"{obj.name}/{pt.link}"})

    def free(k: int, q: np.ndarray) -> bool:
        scene.sync({obj.name: {pt.joint: joints[k]}})
        return not scene.colliding_pairs(q, allowed)

    home = np.asarray(scene.robot.spec.home, dtype=float)
    try:
        return any(_followed(scene, initiation.grasps[i], poses, home, free) == len(poses)
                   for i in initiation.ranked_by_success(list(range(len(initiation.grasps)))))
    finally:
        scene.sync({obj.name: {pt.joint: joints[0]}})


def reach_gap(scene: PlanningScene, skill: CIP, part: str, start: float) -> ReachGap | None:
    """The gap if no grasp of ``skill`` on ``part`` is reachable all the way from ``start`` (fraction of
    travel) to the nearest fraction its β accepts; the other parts as in ``scene``. Best grasps first,
    so a reachable part usually costs one grasp's descents."""
    initiation = skill.initiation
    if initiation is None or not initiation.grasps:
        return None
    fractions, _, poses = _travel(scene, skill, part, start)
    home = np.asarray(scene.robot.spec.home, dtype=float)
    furthest = 0
    for i in initiation.ranked_by_success(list(range(len(initiation.grasps)))):
        furthest = max(furthest, _followed(scene, initiation.grasps[i], poses, home))
        if furthest == len(poses):
            return None
    reached = float(fractions[furthest - 1]) if furthest else None
    return ReachGap(part, float(fractions[furthest]), reached, len(initiation.grasps))


def first_gap(scene: PlanningScene, steps: Sequence[tuple[CIP, str]]) -> tuple[int, ReachGap] | None:
    """The first of a plan's steps (its skill and the part β tests) whose part the arm cannot follow, and
    the gap; each part starts where the plan's earlier steps leave it (their β's nearest fraction), else
    where it is in ``scene`` (synced to the world)."""
    start: dict[str, float] = {}
    for k, (skill, part) in enumerate(steps):
        begin = start.get(part, scene_fraction(scene, part))
        gap = reach_gap(scene, skill, part, begin)
        if gap is not None:
            return k, gap
        start[part] = target_fraction(begin, skill.spec.success.joint)
    return None


def planned_positions(scene: PlanningScene, before: Sequence[tuple[CIP, str]]) -> dict[str, dict[str, float]]:
    """The scene's joint positions with each part of ``before`` (skill, part) moved, in turn, to the
    nearest fraction its skill's β accepts: the parts as those steps will leave them."""
    positions = {name: dict(q) for name, q in scene.joint_positions.items()}
    for skill, part in before:
        obj, pt = scene.scene.part(part)
        start = float(travel_fraction(positions[obj.name][pt.joint], pt.closed, pt.open))
        positions[obj.name][pt.joint] = pt.closed + target_fraction(start, skill.spec.success.joint) * (pt.open - pt.closed)
    return positions
