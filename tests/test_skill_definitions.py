"""Skill definitions as data (``domains/<d>/skills.yaml``, ``docs/skills.md``): the shipped tasks are
definitions, a bad definition is one line naming the file and the field before anything trains, a
closing definition's reward, expert and skill file go towards its β."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from cip_tamp.errors import ConfigError
from cip_tamp.learning import CipEnv
from cip_tamp.learning.experts import ArticulationExpert
from cip_tamp.learning.rewards import progress
from cip_tamp.learning.run_record import option_differences
from cip_tamp.learning.tasks import TASKS, by_task, resolve_task, task
from cip_tamp.learning.train_args import TrainArgs
from cip_tamp.scene.conditions import JointFraction
from cip_tamp.scene.skill_definitions import load_definitions
from cip_tamp.schema import to_dict

torch.set_num_threads(1)
ROOT = Path(__file__).resolve().parents[1]
GOOD = {"object_type": "drawer", "part": "drawer1", "success": "closed", "precondition": ["(not (closed ?o))"],
        "add": ["(closed ?o)"], "delete": ["(open ?o)"], "setup": {"door1": "open", "drawer1": "open"}}


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], check=False, capture_output=True,
                          text=True, env=env, timeout=600)


def test_the_paper_and_kitchen_tasks_are_definitions_under_their_old_names():
    expected = {"door": ("door", "open_door", "door1"), "drawer": ("drawer", "open_drawer", "drawer1"),
                "slide": ("slide", "push_slide", "slide1"), "lever": ("lever", "pull_lever", "lever1"),
                "open_door": ("kitchen", "open_door", "door1"), "open_drawer": ("kitchen", "open_drawer", "drawer1")}
    for name, (domain, skill, part) in expected.items():
        t = TASKS[name]
        assert (t.domain, t.name, t.part, t.direction, t.success) == (domain, skill, part, "open", "open")
        assert resolve_task("", domain, skill) == t  # --domain D --skill NAME names the same definition
    assert TASKS["open_drawer"].setup == (("door1", 0.9),)  # the door preset open, as before
    assert TASKS["door"].grasp_pitches == (0.0, 0.3) and TASKS["slide"].grasp_pitches == (0.0,)


def test_the_direction_follows_from_beta():
    kitchen = load_definitions("kitchen")
    assert kitchen["close_drawer"].direction == "close" and kitchen["close_drawer"].target == 0.0
    assert kitchen["open_door"].target == 1.0


@pytest.mark.parametrize("change, field", [
    ({"add": ["(opn ?o)"]}, "add[0]"),  # unknown predicate
    ({"precondition": ["(not (closed ?x))"]}, "precondition[0]"),  # unknown variable
    ({"part": "drawer9"}, "part"),
    ({"object_type": "drawr"}, "object_type"),
    ({"success": "blocks"}, "success"),  # a predicate, but not one tested on a joint
    ({"success": "shut"}, "success"),  # not a predicate
    ({"delete": ["(closed ?o)"]}, "delete[0]"),  # deletes what β makes true
    ({"add": ["(open ?o)"], "delete": []}, "add[0]"),  # adds what β excludes
    ({"direction": "open"}, "direction"),  # β closes the drawer
    ({"setup": {"door1": "ajarr"}}, "setup.door1"),
    ({"setup": {"door1": [0.9, 0.6]}}, "setup.door1"),  # an inverted range
    ({"setup": {"door1": [0.6, 1.2]}}, "setup.door1"),  # past the open end
    ({"setup": {"door1": [0.6, 0.8, 1.0]}}, "setup.door1"),  # neither a fraction nor [low, high]
    ({"horizon": 5}, "horizon"),
    ({"colour": "red"}, "colour"),  # unknown key
])
def test_a_bad_definition_names_the_file_and_field(tmp_path, change, field):
    file = tmp_path / "my_skills.yaml"
    file.write_text(yaml.safe_dump({"close_drawer": {**GOOD, **change}}))
    with pytest.raises(ConfigError) as err:
        resolve_task("", "kitchen", "close_drawer", file)
    assert str(file) in str(err.value) and f"'{field}'" in str(err.value) and "\n" not in str(err.value)


def test_train_refuses_a_bad_definition_in_one_line_and_writes_nothing(tmp_path):
    file = tmp_path / "my_skills.yaml"
    file.write_text(yaml.safe_dump({"close_drawer": {**GOOD, "delete": ["(closed ?o)"]}}))
    out = tmp_path / "run"
    done = _cli("train", "--domain", "kitchen", "--skill", "close_drawer", "--definitions", str(file),
                "--episodes", "1", "--out", str(out))
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and str(file) in lines[0] and "delete[0]" in lines[0], done.stderr
    assert not out.exists()


def test_the_good_definition_of_those_loads_from_a_file_the_user_names(tmp_path):
    file = tmp_path / "my_skills.yaml"
    file.write_text(yaml.safe_dump({"close_drawer": GOOD}))
    d = resolve_task("", "kitchen", "close_drawer", file)
    assert (d.task, d.direction, d.success_test, d.source) == ("kitchen.close_drawer", "close",
                                                              JointFraction(at_most=0.05), str(file))


def test_a_setup_range_is_drawn_anew_at_every_reset(tmp_path):
    """``setup: {door1: [low, high]}``: each episode starts the door somewhere else in the range, so a
    skill trains over the start states it will meet (a fraction or a predicate stays one state)."""
    file = tmp_path / "my_skills.yaml"
    file.write_text(yaml.safe_dump({"close_door": {
        "object_type": "door", "part": "door1", "success": "closed", "precondition": ["(not (closed ?o))"],
        "add": ["(closed ?o)"], "delete": ["(open ?o)"], "setup": {"door1": [0.7, 1.0], "drawer1": 0.0}}}))
    definition = resolve_task("", "kitchen", "close_door", file)
    assert definition.setup == (("door1", (0.7, 1.0)), ("drawer1", 0.0))
    env = CipEnv(definition, "e2e")
    try:
        starts = []
        for seed in range(4):
            env.reset(seed=seed)
            starts.append(env.fraction())
    finally:
        env.close()
    assert all(0.7 <= f <= 1.0 for f in starts), starts
    assert len({round(f, 3) for f in starts}) == 4, starts


def test_progress_is_signed_towards_beta():
    """The reward's progress term: opening as before (f), closing −f, a band minus the distance to it."""
    assert progress(JointFraction(at_least=0.8), 0.3) == 0.3
    assert progress(JointFraction(at_most=0.05), 0.3) == -0.3
    band = JointFraction(at_least=0.2, at_most=0.6)
    assert progress(band, 0.9) < progress(band, 0.7) < progress(band, 0.4) == 0.0 and progress(band, 0.1) < 0


@pytest.mark.slow
def test_the_expert_closes_the_drawer_of_a_closing_definition():
    """The drawer starts open (the definition's setup); the expert drives it into β's band, and the
    env's reward is positive for the closing steps."""
    env = CipEnv("close_drawer", "cip_bc")
    expert = ArticulationExpert(env)
    try:
        env.reset(seed=0, options={"scene_seed": 3})
        assert env.fraction() > 0.8
        expert.reset()
        rewards, step = [], {"success": False}
        for _ in range(env.horizon):
            _, r, terminated, truncated, step = env.step(expert())
            rewards.append(r)
            if terminated or truncated:
                break
        assert step["success"], step
        assert env.fraction() <= 0.05
        assert sum(rewards) > 0.0
    finally:
        env.close()


@pytest.mark.slow
def test_train_any_defined_skill_writes_the_definitions_pddl_and_beta(tmp_path):
    out = tmp_path / "run"
    done = _cli("train", "--domain", "kitchen", "--skill", "close_drawer", "--ablation", "cip_bc",
                "--episodes", "2", "--demos", "2", "--eval-every", "2", "--checkpoint-every", "1",
                "--eval-episodes", "1", "--pretrain-updates", "10", "--out", str(out), "--no-progress")
    assert done.returncode == 0, done.stderr
    skill = yaml.safe_load((out / "skill" / "skill.yaml").read_text())
    assert skill["name"] == "close_drawer"
    definition = task("close_drawer")
    assert skill["pddl"]["add"] == ["(closed ?o)"] and skill["pddl"]["delete"] == list(definition.delete)
    assert skill["pddl"]["parameters"] == definition.parameters
    assert skill["pddl"]["precondition"][0] == "(not (closed ?o))"
    assert skill["success"] == {"object": "o", "joint": {"at_least": None, "at_most": 0.05}}
    assert np.isclose(float(skill["components"]["training"]["demonstrations"]), 2)


def test_a_run_from_before_skill_definitions_resumes_with_its_task():
    """Its ``run.json`` has no --domain/--skill/--definitions: it named the skill by --task alone."""
    old = {k: v for k, v in to_dict(TrainArgs(task="slide")).items() if k not in ("domain", "skill", "definitions")}
    assert option_differences(old, to_dict(TrainArgs(task="slide"))) == []
    assert option_differences(old, to_dict(TrainArgs(domain="kitchen", skill="close_drawer")))


def test_two_definitions_with_one_task_name_are_refused():
    kitchen = load_definitions("kitchen")
    twin = dataclasses.replace(kitchen["close_door"], task="close_drawer")
    with pytest.raises(ConfigError, match="field 'task': 'close_drawer' is also the task of close_drawer"):
        by_task([kitchen["close_drawer"], twin])
