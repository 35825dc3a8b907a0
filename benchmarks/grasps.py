"""Grasp figures: per domain, time from the cameras to the filtered grasp set, and grasps kept / sampled.

``seconds`` covers rendering two 320x240 views, segmentation, merging, normals, candidate sampling
and every filter (closing region, antipodal, cloud and scene collision, IK + planning-scene check);
building the planning scene is not counted (done once per scene). ``kept``: grasps that pass every
filter; ``sampled``: candidate poses generated. Full runs average over three scene seeds.
"""

from __future__ import annotations

import numpy as np

from cip_tamp.cip.grasp_search import find_grasps
from cip_tamp.motion import PlanningScene
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.world import World

PARTS = {"door": "door1", "drawer": "drawer1", "slide": "slide1", "lever": "lever1"}


def run(quick: bool = False) -> dict:
    seeds = (0,) if quick else (0, 1, 2)
    model = RobotModel(load_robot_spec("panda"))
    figures = {}
    for domain, part in PARTS.items():
        rows = []
        for seed in seeds:
            with World.from_domain(domain, seed=seed) as world:
                search = find_grasps(world, PlanningScene(model, world.scene), part)
                rows.append((search.seconds, len(search.reachable), search.sampled))
        seconds, kept, sampled = np.mean(rows, axis=0)
        figures[domain] = {"seconds": float(seconds), "kept": float(kept), "sampled": float(sampled)}
    return figures
