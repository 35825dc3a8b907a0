"""The executor reads a skill's part frame from its file: a scripted open_door whose spec says "part"
(actions in the mirrored part frame, a 21-entry part-frame observation) opens a left-hinged door."""

from __future__ import annotations

import numpy as np
import pytest

from cip_tamp.action_config import ACTION_NAMES, ActionConfig
from cip_tamp.cip import spec_from_dict
from cip_tamp.cip.observation import ObservationReading, observation_names, policy_observation
from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
from cip_tamp.schema import to_dict
from cip_tamp.tamp import SkillLibrary, load_planning_domain, parse_goal
from cip_tamp.tamp.executor import Executor
from cip_tamp.world import World

READING = ObservationReading("part", observation_names(joints=False))


class RecordingFollower(HandleFollower):
    """The scripted π, keeping every observation the executor hands it."""

    def __init__(self, reading: ActionConfig) -> None:
        super().__init__(reading=reading)
        self.seen: list[np.ndarray] = []

    def __call__(self, observation: np.ndarray | None = None) -> np.ndarray:
        self.seen.append(np.asarray(observation))
        if len(self.seen) == 1:  # the first observation is the part-frame one, built here independently
            assert np.allclose(observation, policy_observation(self.world, self.part, READING))
        return super().__call__(observation)


@pytest.mark.slow
def test_a_part_frame_skill_opens_a_left_hinged_door_seeing_its_own_observation():
    reading = ActionConfig(frame="part")
    spec = spec_from_dict({
        "name": "open_door_scripted", "version": 1, "object_type": "door",
        "pddl": {"parameters": {"o": "door"}, "precondition": ["(not (open ?o))"], "add": ["(open ?o)"],
                 "delete": ["(closed ?o)"]},
        "success": {"object": "o", "joint": {"at_least": 0.8}},
        "observation": {"dim": READING.dim, "names": list(READING.names), "frame": "part"},
        "action": {"dim": len(ACTION_NAMES), "names": list(ACTION_NAMES), "config": to_dict(reading)},
        "components": {"policy": {"kind": "scripted", "class": "HandleFollower"}},
    })
    follower = RecordingFollower(reading)
    library = SkillLibrary()
    library.register(ScriptedSkill(spec, follower))
    with World.from_domain("kitchen_left", seed=0) as world:
        report = Executor(world, library, load_planning_domain("kitchen_left"), seed=0).run(
            "(open door1)", parse_goal("(open door1)"))
    assert report.success, report.steps[-1].attempts[-1].reason
    assert follower.seen and {o.shape for o in follower.seen} == {(21,)}
    # handle offset in the mirrored part frame: the hand holds the handle, so it stays within a few cm
    assert np.max(np.abs(follower.seen[0][-3:])) < 0.05
