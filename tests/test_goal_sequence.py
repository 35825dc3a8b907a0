"""Goals in sequence in one world (``run --goal A --goal B``): every goal checked before anything runs,
each planned from the world the previous one left, one report holding every goal."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cli_fixtures import assert_refused, run_cli

from cip_tamp.control.execution import ExecutionReport
from cip_tamp.paths import data_dir
from cip_tamp.tamp import SkillLibrary, load_planning_domain, parse_goal
from cip_tamp.tamp.executor import Executor
from cip_tamp.world import World


def _run(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "run", "--domain", "kitchen",
                           "--out", str(tmp_path / "run"), *args], capture_output=True, text=True, check=False)


def _library(tmp_path: Path, *names: str) -> Path:
    """A skill library of these shipped skills only: what the test needs, whatever else gets shipped."""
    for name in names:
        shutil.copytree(data_dir("skills") / name, tmp_path / "skills" / name)
    return tmp_path / "skills"


@pytest.mark.slow
def test_each_goal_is_planned_from_the_world_the_previous_goal_left(tmp_path):
    """The door opened by goal 1 stays open: goal 2 plans the drawer alone (1 step, not 2), and goal 3,
    which already holds, plans nothing (0 steps)."""
    out = _run(tmp_path, "--goal", "(open door1)", "--goal", "(open drawer1)", "--goal", "(open door1)")
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["success"] and report["failure"] == "" and report["not_run"] == []
    assert [g["goal"] for g in report["goals"]] == ["(open door1)", "(open drawer1)", "(open door1)"]
    assert [g["plan"] for g in report["goals"]] == [["open_door door1"], ["open_drawer drawer1"], []]
    assert [[s["action"] for s in g["steps"] if s["success"]] for g in report["goals"]] == [
        ["open_door door1"], ["open_drawer drawer1"], []]
    assert all(g["success"] for g in report["goals"])
    assert report["wall_time_s"] >= sum(g["wall_time_s"] for g in report["goals"])
    assert out.stdout.count("goal reached") == 3 and "all 3 goals reached" in out.stdout
    assert "goal 2 of 3: (open drawer1)" in out.stdout and "plan: empty, the goal already holds" in out.stdout


@pytest.mark.slow
def test_the_shipped_skills_open_the_kitchen_and_close_it_again(tmp_path):
    """Four steps in one world: the door, then the drawer behind it; the drawer shut first (it stands in
    the door's way), then the door."""
    out = _run(tmp_path, "--goal", "(open drawer1)", "--goal", "(and (closed drawer1) (closed door1))")
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["success"]
    # no transit touches anything; a compliant back-off after a blocked retreat may still brush the opened
    # door (seed 0, after the drawer): the recoveries' contacts are issue #28's, counted by bench composition
    assert not [c for c in report["unexpected_contacts"] if not c.startswith("recover:")], report
    assert [[s["action"] for s in g["steps"]] for g in report["goals"]] == [
        ["open_door door1", "open_drawer drawer1"], ["close_drawer drawer1 door1", "close_door door1"]]


@pytest.mark.slow
def test_the_first_goal_that_fails_stops_the_run_and_is_named(tmp_path):
    """(closed door1) holds in the reset kitchen, so it passes the check up front; once goal 1 opened the
    door no registered skill (the opening ones only) closes it again: goal 2 fails, goal 3 never runs,
    goal 1's steps are kept."""
    skills = _library(tmp_path, "open_door", "open_drawer")
    out = _run(tmp_path, "--no-default-skills", "--skills", str(skills), "--goal", "(open door1)",
               "--goal", "(closed door1)", "--goal", "(open drawer1)")
    assert out.returncode == 1, out.stdout + out.stderr
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert not report["success"] and report["not_run"] == ["(open drawer1)"]
    first, second = report["goals"]
    assert first["success"] and [s["action"] for s in first["steps"]] == ["open_door door1"]
    assert not second["success"] and second["steps"] == [] and "missing skill" in second["failure"]
    assert report["failure"].startswith("goal 2 (closed door1): ") and "missing skill" in report["failure"]
    assert "goal 2 of 3: (closed door1)" in out.stdout and "goal 3" not in out.stdout


@pytest.mark.parametrize("goals, fragments", [
    (("(open door1)", "(open drawer9)"), ("goal 2 (open drawer9)", "drawer9")),
    (("(open door1)", "(open drawer1"), ("goal 2", "goal")),
    (("(open door1)", "(and (open door1) (not (open door1)))"), ("goal 2", "contradicts itself")),
])
def test_every_goal_is_checked_before_anything_runs(goals, fragments, tmp_path, capsys):
    args = [a for goal in goals for a in ("--goal", goal)]
    assert_refused(capsys, "run", "--domain", "kitchen", *args, "--out", str(tmp_path / "run"), fragments=fragments)
    assert not (tmp_path / "run").exists()


def test_a_later_goal_no_registered_skill_reaches_is_refused_up_front(tmp_path, capsys):
    """With the door skill alone, the drawer is out of reach whatever goal 1 leaves behind: any state a
    run gets to is reached from the reset scene by the same skills, so the check from there is sound."""
    skills = _library(tmp_path, "open_door")
    assert_refused(capsys, "run", "--domain", "kitchen", "--no-default-skills", "--skills", str(skills),
                   "--goal", "(open door1)",
                   "--goal", "(open drawer1)", "--out", str(tmp_path / "run"),
                   fragments=("goal 2 (open drawer1)", "missing skill"))
    assert not (tmp_path / "run").exists()


def test_plan_takes_one_goal_and_says_where_sequences_go(capsys):
    assert_refused(capsys, "plan", "--domain", "kitchen", "--goal", "(open door1)", "--goal", "(open drawer1)",
                   fragments=("one --goal", "cip-tamp run"))


def test_evaluate_runs_the_goals_in_sequence_in_each_scene(capsys):
    """Goals that hold in the reset kitchen: one real scene, no motion; the result names both goals."""
    code, out, err = run_cli(capsys, "evaluate", "--domain", "kitchen", "--goal", "(closed door1)",
                             "--goal", "(closed drawer1)", "--scenes", "1", "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["goal"] == "(closed door1) then (closed drawer1)" and result["success_rate"] == 1.0


def test_evaluate_checks_every_goal_before_the_first_scene(capsys):
    assert_refused(capsys, "evaluate", "--domain", "kitchen", "--goal", "(closed door1)", "--goal", "(open drawer9)",
                   "--scenes", "3", fragments=("goal 2 (open drawer9)", "drawer9"))


def test_each_goal_reports_only_the_contacts_of_its_own_run():
    """One executor runs every goal of a sequence: a goal's report must not hold (nor later gain) the
    unexpected contacts of another goal's motions. Each run ends with a transit home; here that transit
    reports one touch."""
    touch = ExecutionReport("transit", 0.0, 0.0, 0.0, frozenset({("panda_hand", "cabinet1", "door")}))
    with World.from_domain("kitchen", seed=0) as world:
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen"))
        go_home = executor._go_home

        def touching_go_home(seed: int = 0) -> bool:
            executor._record([touch])
            return go_home(seed)

        executor._go_home = touching_go_home
        first = executor.run("(closed door1)", parse_goal("(closed door1)"))
        second = executor.run("(closed drawer1)", parse_goal("(closed drawer1)"))
    assert first.success and second.success
    assert first.unexpected_contacts == second.unexpected_contacts == ["transit: panda_hand touched cabinet1/door"]


def _scripted_closer(name: str, object_type: str, parameters: dict, precondition: list, delete: list):
    """A user's closing skill, scripted: π follows the handle towards closed; β is the domain's ``closed``."""
    from cip_tamp.action_config import ACTION_NAMES, ActionConfig
    from cip_tamp.cip import spec_from_dict
    from cip_tamp.cip.observation import OBSERVATION_NAMES
    from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
    from cip_tamp.schema import to_dict

    reading = ActionConfig(frame="world")
    spec = spec_from_dict({
        "name": name, "version": 1, "object_type": object_type, "description": "closes by following the handle",
        "pddl": {"parameters": parameters, "precondition": precondition, "add": ["(closed ?o)"], "delete": delete},
        "success": {"object": "o", "joint": {"at_most": 0.05}},
        "observation": {"dim": len(OBSERVATION_NAMES), "names": list(OBSERVATION_NAMES)},
        "action": {"dim": len(ACTION_NAMES), "names": list(ACTION_NAMES), "config": to_dict(reading)},
        "components": {"policy": {"kind": "scripted", "class": "HandleFollower"}}})
    return ScriptedSkill(spec, HandleFollower(reading=reading, towards=0.0))


@pytest.mark.slow
def test_a_drawer_opened_by_one_goal_is_closed_by_the_next(tmp_path):
    """Open, then close again in one world: the executor runs a closing skill (β a band at the closed end,
    π's follow-through past it towards closed), and re-grounding after the open drawer makes the kitchen's
    ``obstructs`` true, which the closing skill's effect deletes."""
    from cip_tamp.tamp.goals import Goal
    from cip_tamp.tamp.session import RunRequest, execute_goal

    library = SkillLibrary.load(_library(tmp_path, "open_door", "open_drawer"))
    library.register(_scripted_closer("close_drawer_scripted", "drawer", {"o": "drawer", "d": "door"},
                                      ["(not (closed ?o))"], ["(open ?o)", "(obstructs ?o ?d)"]))
    first, second = (Goal(text, parse_goal(text)) for text in ("(open drawer1)", "(closed drawer1)"))
    request = RunRequest("kitchen", first.text, first.formula, seed=0, out=tmp_path / "run", later_goals=(second,))
    report = execute_goal(request, library=library)
    assert report.success, report.failure
    plans = [goal.plan for goal in report.goals]
    assert plans == [["open_door door1", "open_drawer drawer1"], ["close_drawer_scripted drawer1 door1"]]
    closing = report.goals[1].steps[0].attempts[-1]
    assert closing.reason == "success" and closing.opened_fraction <= 0.05
