"""A step whose part fell back out of β after release is retried with the next grasp, within the step:
it costs no replan (a run has one), and a β weaker than the step's effects is still not retried."""

from __future__ import annotations

import dataclasses
import importlib.util
from pathlib import Path

import pytest

from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
from cip_tamp.cip.spec import PddlAction
from cip_tamp.scene.conditions import travel_fraction
from cip_tamp.tamp import SkillLibrary, parse_goal
from cip_tamp.tamp.executor import ExecutorConfig
from cip_tamp.tamp.session import RunRequest, execute_goal

ROOT = Path(__file__).resolve().parents[1]


class DraggedBackOnce(HandleFollower):
    """Opens the part; in its first execution only, once past ``beta`` it drags the part back to half way
    (the hand lets a door slip and pulls it back below β, as measured in a three-cabinet scene)."""

    def __init__(self, beta: float, **kwargs) -> None:
        super().__init__(**kwargs)
        self.beta, self.executions = beta, 0

    def start(self, world, part, towards=None) -> None:
        super().start(world, part, towards)
        self.executions += 1

    def __call__(self, observation=None):
        q = self.world.object_joint_state(self.part)[0]
        if self.executions == 1 and travel_fraction(q, self.part_spec.closed, self.part_spec.open) >= self.beta:
            self.towards = 0.5
        return super().__call__(observation)


def _scripted_drawer(policy: HandleFollower) -> ScriptedSkill:
    spec = importlib.util.spec_from_file_location("scripted_skill", ROOT / "examples" / "scripted_skill.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    spec = module.scripted_open_drawer().spec  # the drawer domain has no doors: no door in its precondition
    pddl = PddlAction(parameters={"o": "drawer"}, precondition=("(not (open ?o))",), add=("(open ?o)",),
                      delete=("(closed ?o)",))
    return ScriptedSkill(dataclasses.replace(spec, pddl=pddl), policy)


@pytest.mark.slow
def test_a_part_that_fell_back_out_of_beta_is_retried_with_the_next_grasp_not_replanned():
    library = SkillLibrary([_scripted_drawer(DraggedBackOnce(beta=0.8))])
    request = RunRequest("drawer", "(open drawer1)", parse_goal("(open drawer1)"),
                         config=ExecutorConfig(max_replans=0, turn_back_slack=1.0))
    # turn_back_slack 1: no turn-back stop, so the dragged-back part is let go below β
    # (with it, the hand returns the part into β before letting go: tests/test_release_hold.py)
    report = execute_goal(request, library=library)
    assert report.success, report.failure
    (step,) = report.steps
    first, second = step.attempts
    assert first.reason == "effects_not_held" and first.phase == "tail" and not first.success
    assert "fell back to 0." in first.detail and first.grasp != second.grasp
    assert second.success and step.effects_hold and report.replans == 0
