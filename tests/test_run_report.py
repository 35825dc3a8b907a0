"""What a run's report and printout say about failed steps (no simulator: reports built as the executor
leaves them)."""

from __future__ import annotations

import json

from cip_tamp.cli.run import _print_step
from cip_tamp.tamp import evaluation, parse_goal
from cip_tamp.tamp import report as run_report
from cip_tamp.tamp.report import Attempt, RunReport, StepReport
from cip_tamp.tamp.session import RunRequest


def test_a_failed_step_names_the_phase_and_reason_of_its_last_attempt_and_the_furthest_apart(tmp_path, capsys):
    step = StepReport("open_door door1", attempts=[Attempt(3, 0.9, "policy", reason="stuck", detail="no motion"),
                                                   Attempt(5, 0.4, "head", reason="no_head_plan", detail="IK")])
    step.conclude()
    assert (step.phase, step.failure_reason, step.detail, step.furthest_phase) == ("head", "no_head_plan", "IK",
                                                                                  "policy")
    assert not step.success and step.grasp == {"index": 5, "score": 0.4}
    _print_step(step)
    assert "open_door door1" in (line := capsys.readouterr().err) and "FAILED at head: no_head_plan (furthest: policy)" in line
    saved = json.loads(RunReport("(open door1)", 0, steps=[step]).save(tmp_path / "report.json").read_text())
    assert saved["steps"][0]["phase"] == "head" and saved["steps"][0]["furthest_phase"] == "policy"


def test_a_step_whose_grasp_succeeded_but_whose_effects_do_not_hold_failed(capsys):
    step = StepReport("open_drawer drawer1", attempts=[Attempt(0, 0.9, "policy", success=True, reason="success")])
    step.conclude()
    assert step.success and step.phase == step.furthest_phase == "done"
    step.effects_failed("re-grounded after the step, (open drawer1) does not hold")
    _print_step(step)
    assert not step.success and not step.effects_hold
    assert "FAILED at tail: effects_not_held" in capsys.readouterr().err


def _door_redone_then_drawer_stuck() -> RunReport:
    """The door sprang back (its effects did not hold), a replan opened it, then the drawer got stuck."""
    report = RunReport("(open drawer1)", 4, plan=["open_door door1", "open_drawer drawer1",
                                                  "(replan) open_door door1", "(replan) open_drawer drawer1"],
                       replans=1)
    report.steps = [StepReport("open_door door1", phase="tail", failure_reason="effects_not_held"),
                    StepReport("open_door door1", phase="done", success=True, effects_hold=True),
                    StepReport("open_drawer drawer1", phase="policy", failure_reason="stuck")]
    for step in report.steps:
        step.furthest_phase = step.phase
    return report


def test_run_and_evaluate_name_the_step_that_finally_failed(monkeypatch):
    monkeypatch.setattr(evaluation, "execute_goal", lambda request: _door_redone_then_drawer_stuck())
    result = evaluation.evaluate_goal(RunRequest("kitchen", "(open drawer1)", parse_goal("(open drawer1)")), 2,
                                 progress=False)
    assert result["failures"] == {"open_drawer drawer1 failed at policy: stuck": 2}
    report = _door_redone_then_drawer_stuck()
    assert run_report.run_failure(report) == "open_drawer drawer1 failed at policy: stuck"  # as `run` says
    report.replan_error = "no skill sequence reaches the goal: ..."
    assert run_report.run_failure(report).endswith("; replanning found no plan: no skill sequence reaches the goal: ...")


def test_a_run_whose_steps_all_succeeded_but_whose_goal_does_not_hold():
    report = _door_redone_then_drawer_stuck()
    report.steps = report.steps[:2]
    assert run_report.run_failure(report) == "the goal does not hold after the plan ran"
    report.success = True
    assert run_report.run_failure(report) == ""
