"""``cip-tamp plan`` as a whole process: ``--json`` output, and a start-up that imports only what planning
uses (no torch: a skill's weights are read with safetensors' numpy half, so planning never loads torch)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from skill_fixtures import write_kitchen_skills

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def skills(tmp_path_factory):
    return write_kitchen_skills(tmp_path_factory.mktemp("lib"))


def _python(*argv: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, *argv], check=False, capture_output=True, text=True, env=env, cwd=ROOT,
                          timeout=120)


def _cli(*argv: str) -> subprocess.CompletedProcess:
    return _python("-m", "cip_tamp.cli.main", *argv)


def test_plan_json_is_a_list_of_step_strings(skills):
    done = _cli("plan", "--domain", "kitchen", "--goal", "(open drawer1)", "--skills", str(skills), "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == ["open_door door1", "open_drawer drawer1"]
    assert "2 step(s)" in done.stderr  # the summary stays on stderr


def test_plan_json_of_a_goal_that_already_holds_is_an_empty_list(skills):
    done = _cli("plan", "--domain", "kitchen", "--goal", "(closed drawer1)", "--skills", str(skills), "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == []


def test_plan_does_not_import_torch(skills):
    """The fixture skills carry MLP weights: loading them to plan must not pull in torch (about 1.5 s)."""
    check = ("import sys; from cip_tamp.cli.main import main; code = main(sys.argv[1:]); "
             "print('torch' in sys.modules, file=sys.stderr); sys.exit(code)")
    done = _python("-c", check, "plan", "--domain", "kitchen", "--goal", "(open drawer1)", "--skills", str(skills))
    assert done.returncode == 0, done.stderr
    assert done.stderr.splitlines()[-1] == "False", "plan imported torch"


def _modules_after(*argv: str) -> tuple[int, set[str]]:
    """Exit code of ``cip-tamp ARGV`` in a fresh process, and which heavy packages it imported."""
    check = ("import sys; from cip_tamp.cli.main import main; code = main(sys.argv[1:]); "
             "print(*sorted(m for m in ('torch', 'unified_planning', 'pybullet') if m in sys.modules), "
             "file=sys.stderr); sys.exit(code)")
    done = _python("-c", check, *argv)
    return done.returncode, set(done.stderr.splitlines()[-1].split())


def test_skills_list_does_not_import_the_planner(skills):
    """Listing skills reads folders: no unified-planning (its engine stack is most of plan's start-up)."""
    code, heavy = _modules_after("skills", "--skills", str(skills), "list")
    assert code == 0 and heavy == set()


def test_a_malformed_goal_is_refused_before_the_planner_is_imported(skills):
    code, heavy = _modules_after("plan", "--domain", "kitchen", "--goal", "(open drawer1", "--skills", str(skills))
    assert code == 2 and heavy == set()


def test_every_lazy_tamp_name_resolves():
    from cip_tamp import tamp

    assert sorted(tamp.__all__) == sorted(tamp._MODULE_OF)
    assert all(getattr(tamp, name).__name__ == name for name in tamp.__all__)
    with pytest.raises(AttributeError, match="no attribute 'plan_tsk'"):
        tamp.plan_tsk  # noqa: B018


def test_plan_does_not_import_the_engine_stack(skills):
    """Fast Downward runs as a program on PDDL we write: no unified-planning at all, so neither its
    engine stack nor ConfigSpace (which imports scipy.stats, over a second of start-up)."""
    check = ("import sys; from cip_tamp.cli.main import main; code = main(sys.argv[1:]); "
             "print(*sorted(m for m in ('unified_planning', 'unified_planning.engines', 'ConfigSpace', "
             "'scipy.stats', 'up_fast_downward') if m in sys.modules), file=sys.stderr); sys.exit(code)")
    done = _python("-c", check, "plan", "--domain", "kitchen", "--goal", "(open drawer1)", "--skills", str(skills))
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["open_door door1", "open_drawer drawer1"]
    assert done.stderr.splitlines()[-1] == "", f"plan imported {done.stderr.splitlines()[-1]}"
