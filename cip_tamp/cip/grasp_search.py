"""From the world's cameras to reachable grasps: perceive, sample candidates, reach.

Why one function: the CLI picture, the benchmark and the tests must run the same pipeline, and the
executor at plan time does too (with a skill's learned initiation set ranking the result).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import NamedTuple

import pinocchio as pin

from cip_tamp.cip.grasps import ObjectGrasp, to_object_frame
from cip_tamp.cip.reachability import ReachableGrasp, ReachConfig, reachable_grasps
from cip_tamp.motion import PlanningScene
from cip_tamp.perception import (
    CandidateConfig,
    CandidateSet,
    CloudConfig,
    PartCloud,
    SceneObstacles,
    gripper_model,
    perceive_part,
    sample_candidates,
)
from cip_tamp.world import World


@dataclass(frozen=True)
class SearchConfig:
    cloud: CloudConfig = field(default_factory=CloudConfig)
    candidates: CandidateConfig = field(default_factory=CandidateConfig)
    reach: ReachConfig = field(default_factory=ReachConfig)


class GraspSearch(NamedTuple):
    cloud: PartCloud
    candidates: CandidateSet  # perception's survivors (world frame)
    grasps: list[ObjectGrasp]  # the same, in the object frame
    reachable: list[ReachableGrasp]  # indices into ``grasps``, best first
    rejected: dict[str, int]  # every filter's count, perception then reachability
    X_WO: pin.SE3  # the object frame O: the part's handle link
    seconds: float

    @property
    def sampled(self) -> int:
        return self.candidates.sampled


def find_grasps(world: World, scene: PlanningScene, part: str, config: SearchConfig = SearchConfig()) -> GraspSearch:
    """Reachable grasps on ``part``'s handle as the world is now (the planning scene is synced to it)."""
    start = time.perf_counter()
    obj, pt = world.scene.part(part)
    joints = world.object_joint_positions()
    scene.sync(joints)
    cloud = perceive_part(world, obj.name, pt.handle_link, config=config.cloud)
    obstacles = SceneObstacles(world.scene, joints, scene.config.padding)
    candidates = sample_candidates(cloud, gripper_model(world.robot.spec), config.candidates, obstacles)
    X_WO = world.link_pose(obj.name, pt.handle_link)
    grasps = to_object_frame(candidates.candidates, X_WO)
    reach = reachable_grasps(scene, grasps, X_WO, config.reach)
    return GraspSearch(cloud, candidates, grasps, reach.reachable, {**candidates.rejected, **reach.rejected}, X_WO,
                       time.perf_counter() - start)
