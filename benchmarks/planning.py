"""Planning figures: grounding + Fast Downward for the kitchen, and for 20 drawers behind 10 doors.

The skills are *symbolic*: the PDDL halves of ``open_door`` and ``open_drawer`` with no policy -- the
planner needs nothing else, so these figures do not wait for trained skills. ``kitchen_s`` grounds the
kitchen scene (seed 0) and plans ``(open drawer1)``; ``three_cabinets_grounding_s`` grounds
``kitchen_three`` (seed 0: 6 parts, the door/drawer sweeps of every cabinet; the executor re-grounds after each
step); ``large_s`` grounds a generated world where door k blocks drawers 2k and 2k+1 and plans every drawer open. Medians over repeats after one warm-up call
(the first call also imports the engine: ``kitchen_first_s``).
"""

from __future__ import annotations

import math
import statistics
import time

from cip_tamp.cip import Skill, spec_from_dict
from cip_tamp.scene.domain import load_domain
from cip_tamp.tamp import (
    ArticulatedObject,
    TaskPlannerProfile,
    WorldSnapshot,
    ground,
    load_planning_domain,
    parse_goal,
    plan_task,
)
from cip_tamp.tamp.scene_view import SceneView


def _symbolic(name: str, object_type: str, *precondition: str) -> Skill:
    return Skill(spec_from_dict({
        "name": name, "version": 1, "object_type": object_type,
        "description": "symbolic skill for the planning benchmark (no policy)",
        "pddl": {"parameters": {"o": object_type}, "precondition": ["(not (open ?o))", *precondition],
                 "add": ["(open ?o)"], "delete": ["(closed ?o)"]},
        "success": {"object": "o", "joint": {"at_least": 0.8}},
        "observation": {"dim": 1, "names": ["object_fraction"]},
        "action": {"dim": 1, "names": ["unused"]},
    }))


SKILLS = (_symbolic("open_door", "door"),
          _symbolic("open_drawer", "drawer", "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"))


def large_world(doors: int = 10, drawers_per_door: int = 2) -> WorldSnapshot:
    objects = {f"door{k}": ArticulatedObject("door", 0.0, 0.0, math.radians(105)) for k in range(doors)}
    objects |= {f"drawer{i}": ArticulatedObject("drawer", 0.0, 0.0, 0.25) for i in range(doors * drawers_per_door)}
    blocks = tuple(("blocks", f"door{i // drawers_per_door}", f"drawer{i}") for i in range(doors * drawers_per_door))
    return WorldSnapshot(objects, blocks)


def _median(fn, repeats: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def run(quick: bool = False) -> dict:
    repeats = 3 if quick else 10
    domain = load_planning_domain("kitchen")
    profile = TaskPlannerProfile(("fast-downward",))
    scene_domain = load_domain("kitchen")
    scene = scene_domain.sample_scene(0)
    kitchen_goal, large_goal = parse_goal("(open drawer1)"), parse_goal("(forall (?d - drawer) (open ?d))")

    def kitchen():
        return plan_task(domain, SKILLS, SceneView(scene_domain, scene), kitchen_goal, profile)

    def large():
        return plan_task(domain, SKILLS, large_world(), large_goal, profile)

    three = load_domain("kitchen_three")
    three_view, three_domain = SceneView(three, three.sample_scene(0)), load_planning_domain("kitchen_three")
    three_s, _ = _median(lambda: ground(three_domain, three_view), repeats)
    first_s, _ = _median(kitchen, 1)
    kitchen_s, kitchen_plan = _median(kitchen, repeats)
    large_s, large_plan = _median(large, repeats)
    return {
        "kitchen_s": kitchen_s,
        "kitchen_grounding_s": kitchen_plan.grounding_s,
        "kitchen_first_s": first_s,
        "kitchen_plan": [str(s) for s in kitchen_plan.steps],
        "three_cabinets_grounding_s": three_s,
        "large_s": large_s,
        "large_objects": len(large_plan.state.objects),
        "large_plan_steps": len(large_plan.steps),
        "engine": kitchen_plan.engine,
        "repeats": repeats,
    }
