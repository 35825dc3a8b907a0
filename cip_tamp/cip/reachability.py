"""Reachability of grasps: an IK solution within limits and free in the motion layer's planning scene.

Why several IK solutions: the same grasp can be reached with the elbow up or down, the wrist one way
or the other; the one kept is the best by manipulability × joint-limit penalty that is also free
(the paper's "MV"). ``rank=False`` keeps the first free solution found (the naive-IK ablation).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.cip.grasps import ObjectGrasp
from cip_tamp.motion import PlanningScene
from cip_tamp.robot import IKConfig, IKSolution, NoIKSolution, solve_ik
from cip_tamp.schema import require


@dataclass(frozen=True)
class ReachConfig:
    restarts: int = 8  # IK descents per grasp (the first from q_start)
    iterations: int = 50  # per descent: converging ones took under 50 on the handles, failing ones all
    solutions: int = 3  # distinct IK solutions ranked per grasp
    rank: bool = True  # MV ranking; False: the first free solution (naive IK)
    seed: int = 0

    def __post_init__(self) -> None:
        require(self.restarts >= 1, "restarts", "expected at least 1")
        require(self.solutions >= 1, "solutions", "expected at least 1")
        require(self.iterations >= 1, "iterations", "expected at least 1")

    @property
    def ik(self) -> IKConfig:
        """The IK settings these stand for."""
        return IKConfig(max_iterations=self.iterations, restarts=self.restarts, solutions=self.solutions,
                        seed=self.seed)


class ReachableGrasp(NamedTuple):
    index: int  # into the grasp list given
    X_WG: pin.SE3
    ik: IKSolution  # the configuration kept

    @property
    def score(self) -> float:
        return self.ik.score


class Reachability(NamedTuple):
    reachable: list[ReachableGrasp]
    rejected: dict[str, int]  # ik (no solution), collision (every solution collides)


def grasp_solutions(scene: PlanningScene, X_WG: pin.SE3, config: ReachConfig = ReachConfig(),
                    q_start: np.ndarray | None = None) -> list[IKSolution]:
    """The in-limit IK solutions of grasp pose ``X_WG``, MV-ranked unless ``config.rank`` is off; raises
    :class:`~cip_tamp.robot.NoIKSolution`. Why one function: training's start grasps and the executor's
    candidates are reached by the same IK, so a skill trains from the configuration the executor's head
    is then asked to reach first."""
    return solve_ik(scene.robot, X_WG, q_start, config=config.ik, rank=config.rank)


def reachable_grasps(scene: PlanningScene, grasps: Sequence[ObjectGrasp], X_WO: pin.SE3,
                     config: ReachConfig = ReachConfig(), q_start: np.ndarray | None = None,
                     allowed: frozenset[str] = frozenset()) -> Reachability:
    """Grasps at object pose ``X_WO`` with a free in-limit IK solution, best-scored first.

    The planning scene must be synced to the objects' joint positions; the fingers are open there.
    ``allowed`` names scene links (``object/link``) the hand may touch at the grasp: the handle grasped,
    as the head and training's start grasps allow (a hand over a bar's end rests on its post).
    """
    out, rejected = [], {"ik": 0, "collision": 0}
    for i, grasp in enumerate(grasps):
        X_WG = grasp.in_world(X_WO)
        try:
            solutions = grasp_solutions(scene, X_WG, config, q_start)
        except NoIKSolution:
            rejected["ik"] += 1
            continue
        free = next((s for s in solutions if scene.is_free(s.q) or (allowed and not scene.colliding_pairs(s.q, allowed))),
                    None)
        if free is None:
            rejected["collision"] += 1
            continue
        out.append(ReachableGrasp(i, X_WG, free))
    if config.rank:
        out.sort(key=lambda r: -r.score)
    return Reachability(out, rejected)
