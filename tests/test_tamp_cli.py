"""``cip-tamp plan`` and ``cip-tamp skills``: plans on stdout, one-line errors with exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest
from skill_fixtures import write_kitchen_skills

from cip_tamp.cli.bench import load as load_benchmark
from cip_tamp.cli.main import main


@pytest.fixture(scope="module")
def skills(tmp_path_factory):
    return write_kitchen_skills(tmp_path_factory.mktemp("lib"))


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_plan_prints_door_before_drawer(capsys, skills):
    code, out, err = _run(capsys, "plan", "--domain", "kitchen", "--goal", "(open drawer1)", "--skills", str(skills))
    assert code == 0 and out.splitlines() == ["open_door door1", "open_drawer drawer1"]
    assert "2 step(s); fast-downward" in err


def test_plan_from_the_example_problem_file(capsys, skills):
    problem = Path(__file__).parents[1] / "examples" / "kitchen_problem.pddl"
    code, out, _ = _run(capsys, "plan", "--problem", str(problem), "--skills", str(skills))
    assert code == 0 and out.splitlines() == ["open_door door1", "open_drawer drawer1"]
    code, _, err = _run(capsys, "plan", "--problem", str(problem), "--domain", "door", "--skills", str(skills))
    assert code == 2 and "is for domain 'kitchen', not 'door'" in err


@pytest.mark.parametrize(("goal", "message"), [
    ("(open drawer1", "malformed PDDL at column 1"),
    ("(opne drawer1)", "unknown predicate 'opne'; known: ajar, blocks, closed, obstructs, open. Did you mean 'open'?"),
    ("(open drawer9)", "unknown object in goal 'drawer9'; known: door1, drawer1."),
    ("(and (open door1) (closed door1))", "every goal fact is reachable on its own, but the planner proved"),
])
def test_plan_errors_are_one_line_exit_2(capsys, skills, goal, message):
    code, out, err = _run(capsys, "plan", "--domain", "kitchen", "--goal", goal, "--skills", str(skills))
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err


def test_plan_without_skills_names_the_missing_skill(capsys, tmp_path):
    code, _, err = _run(capsys, "plan", "--domain", "kitchen", "--goal", "(open drawer1)", "--no-default-skills",
                        "--skills", str(tmp_path))
    assert code == 2 and "missing skill" in err and "(open drawer1)" in err


def test_skills_list_show_validate_register(capsys, skills, tmp_path):
    code, out, _ = _run(capsys, "skills", "--no-default-skills", "--skills", str(skills), "list")
    assert code == 0 and [line.split()[0] for line in out.splitlines()] == ["open_door", "open_drawer"]
    code, out, _ = _run(capsys, "skills", "--skills", str(skills), "show", "open_drawer")
    assert code == 0 and "(:action open_drawer" in out and "sha256" in out
    code, out, _ = _run(capsys, "skills", "validate", str(skills / "open_door"))
    assert code == 0 and out.startswith("ok: open_door")
    code, out, _ = _run(capsys, "skills", "--skills", str(tmp_path / "new"), "register", str(skills / "open_door"))
    assert code == 0 and (tmp_path / "new" / "open_door" / "skill.yaml").exists()
    code, _, err = _run(capsys, "skills", "--skills", str(tmp_path / "new"), "register", str(skills / "open_door"))
    assert code == 2 and "already registered" in err
    code, _, err = _run(capsys, "skills", "--skills", str(skills), "show", "open_dor")
    assert code == 2 and "Did you mean 'open_door'?" in err


def test_skills_validate_refuses_a_tampered_skill(capsys, tmp_path):
    folder = write_kitchen_skills(tmp_path) / "open_door"
    (folder / "initiation.json").write_text('{"grasps": []}')
    code, _, err = _run(capsys, "skills", "validate", str(folder))
    assert code == 2 and "SHA-256" in err and err.count("\n") == 1


def test_planning_benchmark_quick():
    figures = load_benchmark("planning").run(quick=True)
    assert figures["kitchen_plan"] == ["open_door door1", "open_drawer drawer1"]
    assert figures["large_objects"] == 30 and figures["large_plan_steps"] == 30
    assert figures["kitchen_s"] > 0  # its 0.5 s target is the benchmark's to report, not a timed test
