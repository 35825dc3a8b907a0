"""Register a user-written skill whose π is scripted (not learned) and let the planner use it.

Any object with ``spec``, ``policy`` and ``initiation`` is a CIP (:class:`cip_tamp.cip.CIP`); β is the
spec's ``success`` test. Here π is ``HandleFollower``: it pulls the grasped handle along the part's
articulation model. The kitchen's door
is put open first, so the plan for "(open drawer1)" is the scripted skill alone. A skill's actions
are read as its spec says (``action.config``: scales, stiffness floor and frame, ``world`` or
``tcp``, the hand's axes); π must write them that way.

    python examples/scripted_skill.py [--seed 0] [--out out/scripted] [--frame world|tcp]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.action_config import ACTION_FRAMES, ACTION_NAMES, ActionConfig, ActionFrame
from cip_tamp.cip import spec_from_dict
from cip_tamp.cip.observation import OBSERVATION_NAMES
from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
from cip_tamp.schema import to_dict
from cip_tamp.tamp import SkillLibrary, load_planning_domain, parse_goal
from cip_tamp.tamp.executor import Executor
from cip_tamp.tamp.report import RunReport
from cip_tamp.world import World


def scripted_open_drawer(frame: ActionFrame = "world") -> ScriptedSkill:
    reading = ActionConfig(frame=frame)
    spec = spec_from_dict({
        "name": "pull_drawer_scripted", "version": 1, "object_type": "drawer",
        "description": "pulls a drawer open by following its articulation model (scripted π)",
        "pddl": {"parameters": {"o": "drawer"},
                 "precondition": ["(not (open ?o))", "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"],
                 "add": ["(open ?o)"], "delete": ["(closed ?o)"]},
        "success": {"object": "o", "joint": {"at_least": 0.8}},
        "observation": {"dim": len(OBSERVATION_NAMES), "names": list(OBSERVATION_NAMES)},
        "action": {"dim": len(ACTION_NAMES), "names": list(ACTION_NAMES), "config": to_dict(reading)},
        "components": {"policy": {"kind": "scripted", "class": "HandleFollower"}},
    })
    return ScriptedSkill(spec, HandleFollower(reading=reading))


def main(seed: int = 0, out: Path | None = None, frame: ActionFrame = "world") -> RunReport:
    library = SkillLibrary()
    library.register(scripted_open_drawer(frame))
    with World.from_domain("kitchen", seed=seed) as world:
        world.set_object_joint("door1", 1.6)  # the door stands open: the drawer is free
        executor = Executor(world, library, load_planning_domain("kitchen"), seed=seed)
        report = executor.run("(open drawer1)", parse_goal("(open drawer1)"))
    if out is not None:
        report.save(out / "report.json")
    print("plan:", report.plan, "success:", report.success)
    return report


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--frame", choices=ACTION_FRAMES, default="world")
    args = parser.parse_args()
    main(args.seed, args.out, args.frame)
