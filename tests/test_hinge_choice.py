"""A door's ``hinge:`` as a choice drawn per seed (``hinge: [left, right]``, docs/scenes.md): both sides
occur, a seed repeats its side, a plain side draws nothing, and a wrong one is one line before any work."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from cip_tamp.errors import ConfigError
from cip_tamp.scene.domain import load_domain

KITCHEN = Path(__file__).resolve().parents[1] / "domains" / "kitchen"


def _hinge_axis(domain: str, seed: int) -> float:
    obj, part = load_domain(domain).sample_scene(seed).part("door1")
    return obj.articulation.joint(part.joint).axis[2]


def test_a_hinge_choice_draws_both_sides_and_a_seed_repeats_its_side():
    sides = [_hinge_axis("kitchen_train", seed) for seed in range(12)]
    assert set(sides) == {1.0, -1.0}  # right (+z) and left (-z) hinges
    assert sides == [_hinge_axis("kitchen_train", seed) for seed in range(12)]
    assert {_hinge_axis("kitchen", seed) for seed in range(12)} == {1.0}


def test_a_right_hinge_drawn_from_a_choice_builds_the_kitchens_door():
    """The choice changes nothing but the side: a seed that draws right gives the kitchen's scene."""
    seed = next(s for s in range(12) if _hinge_axis("kitchen_train", s) == 1.0)
    train, kitchen = (load_domain(d).sample_scene(seed).object("cabinet1") for d in ("kitchen_train", "kitchen"))
    assert train.articulation == kitchen.articulation and train.X_WO == kitchen.X_WO


def _scene_with_hinge(folder: Path, hinge: str) -> Path:
    (folder / "scene.yaml").write_text((KITCHEN / "scene.yaml").read_text().replace("hinge: right", f"hinge: {hinge}"))
    for name in ("domain.pddl", "predicates.yaml"):
        (folder / name).write_text((KITCHEN / name).read_text())
    return folder / "scene.yaml"


@pytest.mark.parametrize("bad", ["[left, left]", "[]", "middle"])
def test_a_wrong_hinge_side_names_the_field(tmp_path, bad):
    with pytest.raises(ConfigError, match=r"door.hinge.*\[left, right\]") as err:
        load_domain(_scene_with_hinge(tmp_path, bad))
    assert "\n" not in str(err.value)


def test_a_wrong_hinge_side_is_one_line_and_exit_code_2(tmp_path):
    run = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "plan", "--domain",
                          str(_scene_with_hinge(tmp_path, "[left, up]")), "--goal", "(open door1)"],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 2, run.stderr
    assert run.stderr.count("\n") == 1 and "hinge" in run.stderr and "[left, right]" in run.stderr, run.stderr
