"""A trained policy as a library skill (``skill.yaml`` + ``policy.safetensors`` + ``initiation.json``);
the way back, binding the actor to a loaded skill, is the skill's own (:mod:`cip_tamp.cip.mlp_policy`).

The PDDL and β come from the skill's definition (``domains/<d>/skills.yaml``), β as its predicate's
joint test. Why the env description goes into ``components``: the executor must build exactly the observation the
policy was trained on and judge β with the same threshold; both are read from the skill, not from code.
"""

from __future__ import annotations

from pathlib import Path

from cip_tamp.action_config import ACTION_NAMES, ActionConfig
from cip_tamp.cip import SkillSpec, save_skill, spec_from_dict
from cip_tamp.cip.mlp_policy import Actor
from cip_tamp.cip.observation import BASE_READING, ObservationReading
from cip_tamp.learning.tasks import Task
from cip_tamp.schema import to_dict
from cip_tamp.world import WorldConfig


def skill_spec(task: Task, ablation: str, hidden: tuple[int, ...], training: dict,
               reading: ActionConfig, observation: ObservationReading = BASE_READING) -> SkillSpec:
    return spec_from_dict({
        "name": task.name, "version": 1, "object_type": task.object_type,
        "description": f"{task.name} learned with TD3 ({ablation}) on the '{task.domain}' domain",
        "pddl": {"parameters": dict(task.parameters), "precondition": list(task.precondition),
                 "add": list(task.add), "delete": list(task.delete)},
        "success": {"object": task.object, "joint": to_dict(task.success_test)},
        "observation": {"dim": observation.dim, "names": list(observation.names), "frame": observation.frame},
        "action": {"dim": len(ACTION_NAMES), "names": list(ACTION_NAMES), "config": to_dict(reading)},
        "components": {
            "policy": {"kind": "mlp", "hidden": list(hidden), "activation": "relu", "output": "tanh"},
            "environment": {"task": task.task, "domain": task.domain, "part": task.part, "control_hz": WorldConfig.control_hz,
                            "horizon": task.horizon, "ablation": ablation},
            "initiation": {"kind": "grasp_initiation_set", "candidates": "handle frame, roll x tilt"},
            "training": training,
        },
    })


def save_trained_skill(folder: Path, task: Task, ablation: str, actor: Actor, hidden: tuple[int, ...],
                       initiation: dict, training: dict, reading: ActionConfig,
                       observation: ObservationReading = BASE_READING) -> SkillSpec:
    """Write the skill atomically (replacing an older one in ``folder``); ``initiation`` is
    :meth:`GraspInitiationSet.to_dict`, what the executor rebuilds the skill's I from,
    ``reading`` how the actor's actions are read and ``observation`` what it observes."""
    return save_skill(folder, skill_spec(task, ablation, hidden, training, reading, observation),
                      actor.state_dict(),
                      initiation, overwrite=True)
