"""Bad input is one line on stderr and exit code 2 before any work starts: evaluate's domain, skills and
goal (once, not as a failure per scene), option values such as seeds; and evaluate's --min-success."""

from __future__ import annotations

import subprocess
import sys

import pytest
from cli_fixtures import assert_refused, own_data_folder, run_cli

from cip_tamp.scene import available_domains

KITCHEN_GOAL = ("--domain", "kitchen", "--goal", "(open drawer1)")


def test_evaluate_of_an_unknown_domain_is_one_line_exit_2_as_a_process():
    """The whole command as a user starts it: no scene runs, no success rate of 0 with exit code 0."""
    out = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "evaluate", "--domain", "nosuch",
                          "--goal", "(open drawer1)", "--scenes", "3"], capture_output=True, text=True,
                         check=False, timeout=120)
    assert out.returncode == 2 and out.stdout == "" and "%|" not in out.stderr
    known = ", ".join(available_domains())  # door, drawer, kitchen, kitchen_mirrored, ...
    assert out.stderr == f"cip-tamp evaluate: error: unknown domain 'nosuch'; known: {known}.\n"


@pytest.mark.parametrize("args, fragment", [
    ((*KITCHEN_GOAL, "--no-default-skills", "--skills", "EMPTY"), "missing skill"),
    (("--domain", "kitchen", "--goal", "(open drawer9)"), "unknown object in goal 'drawer9'"),
    (("--domain", "kitchen", "--goal", "(and (open door1) (closed door1))"), "cannot all hold together"),
    ((*KITCHEN_GOAL, "--max-grasps", "0"), "--max-grasps: expected at least 1"),
])
def test_evaluate_refuses_bad_input_before_any_scene_runs(args, fragment, tmp_path, capsys):
    args = tuple(str(tmp_path) if a == "EMPTY" else a for a in args)
    assert_refused(capsys, "evaluate", *args, "--scenes", "3", fragments=(fragment,))


def test_evaluate_of_no_scenes_is_an_option_error(capsys):
    assert_refused(capsys, "evaluate", *KITCHEN_GOAL, "--scenes", "0",
                   fragments=("argument --scenes: expected an integer >= 1, got 0",))


def test_evaluate_refuses_a_broken_domain_before_any_scene_runs(tmp_path, monkeypatch, capsys):
    scene = own_data_folder(tmp_path, monkeypatch) / "domains" / "kitchen" / "scene.yaml"
    scene.write_text(scene.read_text().replace("name: cabinet1", "nmae: cabinet1", 1))
    assert_refused(capsys, "evaluate", *KITCHEN_GOAL, "--scenes", "3",
                   fragments=(f"{scene}: field 'objects[0].nmae': unknown key",))


@pytest.mark.parametrize("rate, code", [(0.5, 0), (0.6, 1)])
def test_evaluate_min_success_fails_a_lower_rate(rate, code, monkeypatch, capsys):
    """--min-success decides the exit code from the measured rate (the scenes are faked: 1 of 2 succeeds)."""
    from cip_tamp.tamp import evaluation

    def two_scenes(request, scenes, *rest, **options):
        rows = [{"seed": s, "success": s == 0, "reason": "" if s == 0 else "x: policy/stuck", "contacts": 0,
                 "wall_s": 1.0} for s in range(scenes)]
        return {"domain": request.domain, "goal": request.goal_text, "first_seed": request.seed,
                "scenes": scenes, "success_rate": 0.5, "failures": {"x: policy/stuck": 1},
                "runs_with_unexpected_contacts": 0, "median_wall_s": 1.0, "per_scene": rows}

    monkeypatch.setattr(evaluation, "evaluate_goal", two_scenes)
    for extra in ((), ("--json",)):
        got, out, err = run_cli(capsys, "evaluate", *KITCHEN_GOAL, "--scenes", "2",
                                "--min-success", str(rate), *extra)
        assert got == code and ("success rate" in out or '"success_rate": 0.5' in out)
        assert ("success rate 0.5 is below --min-success 0.6" in err) == (code == 1)


@pytest.mark.parametrize("rate", ["1.5", "-0.1", "half"])
def test_evaluate_min_success_must_be_a_rate(rate, capsys):
    assert_refused(capsys, "evaluate", *KITCHEN_GOAL, "--min-success", rate,
                   fragments=("argument --min-success: expected a rate from 0 to 1",))


def test_evaluate_min_success_passes_a_measured_rate_that_reaches_it(capsys):
    """A goal that holds in a reset kitchen: one real scene, no motion, success rate 1."""
    code, out, err = run_cli(capsys, "evaluate", "--domain", "kitchen", "--goal", "(closed door1)",
                             "--scenes", "1", "--min-success", "1")
    assert code == 0 and "success rate 100%" in out, err


@pytest.mark.parametrize("args", [
    ("run", *KITCHEN_GOAL),
    ("demo",),
    ("evaluate", *KITCHEN_GOAL),
    ("plan", *KITCHEN_GOAL),
    ("grasps", "--domain", "door"),
    ("train", "--task", "slide", "--episodes", "1"),
])
def test_a_negative_seed_is_one_line_exit_2_at_once(args, tmp_path, capsys):
    out = ("--out", str(tmp_path / "o")) if args[0] not in ("evaluate", "plan") else ()
    assert_refused(capsys, *args, "--seed", "-1", *out,
                   fragments=("argument --seed: expected an integer >= 0, got -1",))
    assert not (tmp_path / "o").exists()
