"""Test fixtures: kitchen skills written to a tmp folder with *random-initialised* small MLP weights.

These are not trained skills and never go into ``skills/``; they exist so the skill file format and
the planner can be tested before the learning layer has produced real ones.
"""

from __future__ import annotations

from pathlib import Path

import torch

from cip_tamp.cip import SkillSpec, save_skill, spec_from_dict

OBSERVATION = ["ee_x", "ee_y", "ee_z", "object_fraction"]
ACTION = ["dx", "dy", "dz"]
BLOCKERS_OPEN = "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"


def spec(name: str, object_type: str, precondition: tuple[str, ...] = ("(not (open ?o))",)) -> SkillSpec:
    return spec_from_dict({
        "name": name, "version": 1, "object_type": object_type,
        "description": "test fixture: random weights",
        "pddl": {"parameters": {"o": object_type}, "precondition": list(precondition),
                 "add": ["(open ?o)"], "delete": ["(closed ?o)"]},
        "success": {"object": "o", "joint": {"at_least": 0.8}},
        "observation": {"dim": len(OBSERVATION), "names": OBSERVATION},
        "action": {"dim": len(ACTION), "names": ACTION},
        "components": {"policy": {"kind": "mlp", "hidden": [8, 8]}},
    })


def open_door() -> SkillSpec:
    return spec("open_door", "door")


def open_drawer() -> SkillSpec:
    return spec("open_drawer", "drawer", ("(not (open ?o))", BLOCKERS_OPEN))


def mlp(seed: int = 0) -> torch.nn.Module:
    torch.manual_seed(seed)
    return torch.nn.Sequential(torch.nn.Linear(len(OBSERVATION), 8), torch.nn.ReLU(),
                               torch.nn.Linear(8, 8), torch.nn.ReLU(), torch.nn.Linear(8, len(ACTION)))


def write_skill(folder: Path, skill: SkillSpec, seed: int = 0) -> Path:
    """``folder/<name>`` with random weights and a small initiation-set record."""
    path = folder / skill.name
    initiation = {"grasps": [[0.1, 0.2, 0.3]], "successes": [1], "attempts": [1]}
    save_skill(path, skill, mlp(seed).state_dict(), initiation)
    return path


def write_kitchen_skills(folder: Path) -> Path:
    write_skill(folder, open_door(), 0)
    write_skill(folder, open_drawer(), 1)
    return folder
