"""Executing plans in PyBullet: a registered scripted skill end to end, a stuck door, bad input."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
from cip_tamp.cip.spec import PddlAction
from cip_tamp.cli.run import _print_step
from cip_tamp.control import Reason
from cip_tamp.scene import load_domain
from cip_tamp.scene.conditions import JointFraction
from cip_tamp.tamp import SkillLibrary, load_planning_domain, parse_goal
from cip_tamp.tamp.executor import Executor, ExecutorConfig
from cip_tamp.tamp.report import Attempt, Failure, Phase, RunReport, StepReport, run_failure
from cip_tamp.tamp.session import RunRequest, execute_goal
from cip_tamp.world import World

ROOT = Path(__file__).resolve().parents[1]


def _example(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
@pytest.mark.parametrize("frame", ["world", "tcp"])
def test_registered_scripted_skill_opens_the_drawer(tmp_path, frame):
    """Also: the executor reads π's actions in the frame the skill's spec names."""
    report = _example("scripted_skill").main(seed=0, out=tmp_path, frame=frame)
    assert report.success and report.plan[0] == "pull_drawer_scripted drawer1"
    step = report.steps[-1]  # a failed first try (e.g. no head plan to any grasp) is replanned
    assert step.phase == "done" and step.effects_hold and step.candidates > 0
    assert step.attempts[-1].reason == "success"
    # π ran on past β (0.8) to the release margin, so letting go cannot leave the drawer short of open
    assert step.attempts[-1].opened_fraction >= 0.8 + ExecutorConfig().release_margin
    assert report.unexpected_contacts == []
    saved = (tmp_path / "report.json").read_text()
    assert '"success": true' in saved and '"plan"' in saved and '"wall_time_s"' in saved


@pytest.mark.slow
def test_a_step_whose_effects_do_not_hold_is_reported_failed_not_ok(tmp_path, capsys):
    """This skill's β (0.3 of the drawer's travel) is weaker than the (open ?o) it claims (0.8): π stops
    at β, the tail runs, and re-grounding shows the drawer not open -- the step must not be 'ok'."""
    drawer = _example("scripted_skill").scripted_open_drawer()
    spec = dataclasses.replace(
        drawer.spec, name="pull_drawer_weak", success=dataclasses.replace(drawer.spec.success, joint=JointFraction(0.3)),
        pddl=PddlAction(parameters={"o": "drawer"}, precondition=("(not (open ?o))",), add=("(open ?o)",),
                        delete=("(closed ?o)",)))
    request = RunRequest("drawer", "(open drawer1)", parse_goal("(open drawer1)"), out=tmp_path,
                         config=ExecutorConfig(max_replans=0))
    report = execute_goal(request, _print_step, SkillLibrary([ScriptedSkill(spec, drawer.policy)]))
    (line,) = [line for line in capsys.readouterr().err.splitlines() if "pull_drawer_weak drawer1" in line]
    assert "FAILED at tail: effects_not_held" in line and " ok " not in line
    saved = json.loads((tmp_path / "report.json").read_text())
    (step,) = saved["steps"]
    assert step["attempts"][-1]["success"]  # β held when π stopped
    assert not step["success"] and not step["effects_hold"] and "(open drawer1) does not hold" in step["detail"]
    assert not saved["success"] and saved["failure"] == "pull_drawer_weak drawer1 failed at tail: effects_not_held"
    assert report.failure == saved["failure"]


@pytest.mark.slow
def test_a_door_too_stiff_to_open_fails_with_reasons_not_a_hang(tmp_path):
    scene = yaml.safe_load((ROOT / "domains/kitchen/scene.yaml").read_text())
    door = scene["objects"][0]["cabinet"]["door"]
    door["friction"], door["catch"] = 500.0, {"angle_deg": 3.0, "torque": 500.0}
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(scene))
    drawer_example = _example("scripted_skill").scripted_open_drawer()
    door_spec = drawer_example.spec.__class__(**{
        **drawer_example.spec.__dict__, "name": "pull_door_scripted", "object_type": "door",
        "pddl": drawer_example.spec.pddl.__class__(parameters={"o": "door"}, precondition=("(not (open ?o))",),
                                                   add=("(open ?o)",), delete=("(closed ?o)",))})
    library = SkillLibrary([ScriptedSkill(door_spec, HandleFollower()), drawer_example])
    with World.from_domain(load_domain(path), seed=0) as world:
        executor = Executor(world, library, load_planning_domain("kitchen"),
                            ExecutorConfig(max_grasps=2, max_replans=0, policy_timeout_steps=100))
        report = executor.run("(open drawer1)", parse_goal("(open drawer1)"))
        assert world.object_joint_state("door1")[0] < 0.1
    assert not report.success and "pull_door_scripted door1" in report.failure
    (step,) = report.steps
    assert 1 <= len(step.attempts) <= 2 and not step.effects_hold
    assert all(a.reason in {"stuck", "timeout", "contact_lost", "joint_limit", "no_head_plan", "grasp_failed"}
               for a in step.attempts)


# Where the kitchen drawer skill left the arm in scene 0 (recorded): forearm and wrist against the
# door it had pushed to its stop, the drawer open at 0.81 of its travel.
ARM_AGAINST_THE_OPEN_DOOR = [0.9011, 0.9963, -2.3372, -2.3188, 1.868, 0.8186, -0.3773]
DOOR_OPEN, DRAWER_OPEN = 1.8237, 0.203


@pytest.mark.slow
def test_going_home_from_against_an_opened_door_leaves_the_door_and_drawer_open():
    with World.from_domain("kitchen", seed=0) as world:
        world.set_object_joint("door1", DOOR_OPEN)
        world.set_object_joint("drawer1", DRAWER_OPEN)
        world.set_arm_positions(np.array(ARM_AGAINST_THE_OPEN_DOOR))
        executor = Executor(world, SkillLibrary(), load_planning_domain("kitchen"))
        executor._sync()
        assert not executor.planning_scene.is_free(world.arm_state()[0])  # no planner accepts this start
        assert executor._go_home()
        assert np.allclose(world.arm_state()[0], world.robot.spec.home, atol=0.05)
        assert abs(world.object_joint_state("door1")[0] - DOOR_OPEN) < 0.05  # rad
        assert abs(world.object_joint_state("drawer1")[0] - DRAWER_OPEN) < 0.005  # m


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], capture_output=True, text=True,
                          check=False)


@pytest.mark.parametrize("goal, message", [
    ("(open drawer1", "goal"),
    ("(open drawer9)", "drawer9"),
    ("(shiny drawer1)", "shiny"),
])
def test_run_rejects_bad_goals_in_one_line(goal, message, tmp_path):
    out = _cli("run", "--domain", "kitchen", "--goal", goal, "--out", str(tmp_path / "run"))
    assert out.returncode == 2, out.stderr
    errors = [line for line in out.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and message in errors[0]
    assert not (tmp_path / "run").exists()


def test_run_without_skills_says_which_is_missing(tmp_path):
    out = _cli("run", "--domain", "kitchen", "--goal", "(open drawer1)", "--no-default-skills",
               "--skills", str(tmp_path), "--out", str(tmp_path / "run"))
    assert out.returncode == 2 and "missing skill" in out.stderr


@pytest.mark.slow
def test_demo_opens_the_door_then_the_drawer_with_the_shipped_skills(tmp_path):
    out = _cli("demo", "--out", str(tmp_path / "demo"))
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads((tmp_path / "demo" / "report.json").read_text())
    assert report["success"] and report["plan"][:2] == ["open_door door1", "open_drawer drawer1"]
    done = [s["action"] for s in report["steps"] if s["success"]]
    assert done == ["open_door door1", "open_drawer drawer1"]
    assert report["unexpected_contacts"] == []
    assert (tmp_path / "demo" / "run.gif").stat().st_size > 10_000


def test_phases_and_reasons_are_enums_the_report_writes_as_their_strings(tmp_path):
    """Phases and stop reasons are enum members in the code; report.json and the one-line failure hold
    the same strings as before (tests and users compare them), including π's reasons from control."""
    assert [p.value for p in Phase] == ["initiation", "head", "grasp", "policy", "tail", "done"]
    stuck = StepReport("open_door door1", attempts=[Attempt(2, 0.5, Phase.POLICY, reason=Reason.STUCK),
                                                    Attempt(4, 0.3, Phase.HEAD, reason=Failure.NO_HEAD_PLAN)])
    stuck.conclude()
    assert stuck.failure_text() == "head: no_head_plan (furthest: policy)"
    weak = StepReport("pull_drawer_weak drawer1", attempts=[Attempt(0, 0.9, Phase.POLICY, True, Reason.SUCCESS)])
    weak.conclude()
    weak.effects_failed("(open drawer1) does not hold")
    assert weak.phase is Phase.TAIL and weak.failure_reason is Failure.EFFECTS_NOT_HELD
    report = RunReport("(open drawer1)", 0, steps=[stuck, weak])
    saved = json.loads(report.save(tmp_path / "report.json").read_text())
    assert [(s["phase"], s["furthest_phase"], s["failure_reason"]) for s in saved["steps"]] == [
        ("head", "policy", "no_head_plan"), ("tail", "tail", "effects_not_held")]
    assert [a["reason"] for a in saved["steps"][0]["attempts"]] == ["stuck", "no_head_plan"]
    assert run_failure(report) == "pull_drawer_weak drawer1 failed at tail: effects_not_held"
