"""docs/your-first-skill.md, run word for word: every ``bash`` block of the doc, in order, in a fresh folder,
with the user's skill library in that folder (``CIP_TAMP_SKILLS``, never the real home). Only two counts are
made smaller: the training episodes (the doc's first evaluation, at episode 10, is kept) and the evaluated
scenes. The plans the run prints must be the ones the doc shows, and ``examples/first_skill.py`` runs the same
flow from Python on the skill the tutorial trained."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from tutorial_doc import blocks, cip_tamp_on_path, run_step

EPISODES = 10  # the doc's 20, cut to its first evaluation
SCENES = 1  # the doc's 20
EXAMPLE = Path(__file__).parents[1] / "examples" / "first_skill.py"


def _shortened(block: str) -> str:
    block = re.sub(r"--episodes \d+", f"--episodes {EPISODES}", block)
    return re.sub(r"--scenes \d+", f"--scenes {SCENES}", block)


def _shown_plans() -> list[list[str]]:
    """The plans the doc shows: the ``text`` blocks that are a plan (one ``action object`` per line)."""
    plans = []
    for text in blocks("text"):
        lines = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith("#")]
        if lines and all(re.fullmatch(r"[a-z_]+ [a-z0-9_]+", line) for line in lines):
            plans.append(lines)
    return plans


@pytest.fixture(scope="module")
def tutorial(tmp_path_factory) -> tuple[Path, dict[str, str], list[subprocess.CompletedProcess]]:
    folder = tmp_path_factory.mktemp("tutorial")
    env = {**cip_tamp_on_path(folder / "bin"), "CIP_TAMP_SKILLS": str(folder / "library")}
    done = []
    for block in blocks():
        step = run_step(_shortened(block), folder, env)
        assert step.returncode == 0, f"$ {block}\n{step.stdout}\n{step.stderr}"
        done.append(step)
    return folder, env, done


@pytest.mark.slow
def test_the_tutorial_trains_registers_plans_and_runs_the_new_skill_with_shipped_ones(tutorial):
    folder, _, steps = tutorial
    commands = [b.strip().splitlines()[0] for b in blocks()]
    assert sum(c.startswith("cip-tamp train") for c in commands) == 1
    assert [len(re.findall(rf"{o} \d+", "".join(blocks()))) for o in ("--episodes", "--scenes")] == [1, 1]
    assert (folder / "library" / "pull_lever" / "skill.yaml").exists()  # registered into the user's library
    shown = _shown_plans()
    printed = [s.stdout.split() for s in steps if s.args[-1].lstrip().startswith("cip-tamp plan")]
    assert [" ".join(p).split() for p in shown] == printed, (shown, printed)  # the doc shows what plan prints
    three = next(p for p in shown if len(p) >= 3)
    assert "pull_lever lever1" in three and {"open_door door1", "open_drawer drawer1"} <= set(three)
    report = json.loads((folder / "out" / "my_run" / "report.json").read_text())
    assert report["success"] and report["plan"] == three
    trained = next(s for s in steps if "cip-tamp train" in s.args[-1])
    assert re.search(rf"episodes {EPISODES} .* eval success 1\.0", trained.stdout), trained.stdout
    evaluated = steps[-1]
    assert f"over {SCENES} scenes" in evaluated.stdout and "success rate 100%" in evaluated.stdout


@pytest.mark.slow
def test_the_python_example_plans_and_runs_the_same_goal(tutorial):
    folder, env, _ = tutorial
    skill = folder / "runs" / "pull_lever" / "skill"
    done = subprocess.run([sys.executable, str(EXAMPLE), str(folder / "my_kitchen"), "--skill", str(skill),
                           "--out", str(folder / "py_run")],
                          cwd=folder, env=env, capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    report = json.loads((folder / "py_run" / "report.json").read_text())
    assert report["success"] and "pull_lever lever1" in report["plan"] and len(report["plan"]) == 3
