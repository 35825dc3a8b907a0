"""Scenes that start in any state: ``initial`` in scene.yaml (a fraction of travel or a range per part),
drawn with the scene's seed, set by the world at every reset, seen by the planner, and held by the physics.
The open-start kitchen (``domains/kitchen_open``) ``extends`` the kitchen with door1 and drawer1 open."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from cli_fixtures import assert_refused, own_data_folder, run_cli

from cip_tamp.errors import ConfigError
from cip_tamp.paths import data_dir
from cip_tamp.scene import load_domain
from cip_tamp.world import World

SEEDS = range(4)
REST_S = 2.0  # simulated seconds a part set open must stay put
MAX_DRIFT = 0.02  # of its travel


def _scene_file(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(("initial", "field", "problem"), [
    ("{door1: 1.5}", "initial.door1", "in [0, 1]"),
    ("{door1: -0.1}", "initial.door1", ">= 0.0"),
    ("{drawer1: [0.9, 0.2]}", "initial.drawer1", "inverted"),
    ("{door9: 0.5}", "initial.door9", "not a part of this scene"),
    ("{door1: open}", "initial.door1", "a number"),
])
def test_a_bad_initial_state_names_the_file_and_the_field(tmp_path, initial, field, problem):
    path = _scene_file(tmp_path, f"extends: kitchen\ninitial: {initial}\n")
    with pytest.raises(ConfigError) as err:
        load_domain(path)
    assert str(err.value).startswith(f"{path}: field '{field}'") and problem in str(err.value), err.value


def test_extends_reuses_the_base_scene_and_a_bad_base_names_the_field(tmp_path):
    own = load_domain(_scene_file(tmp_path, "extends: kitchen\nname: mine\ninitial: {door1: 0.5}\n"))
    kitchen = load_domain("kitchen")
    assert (own.name, own.objects, own.robot) == ("mine", kitchen.objects, kitchen.robot)
    assert own.sample_scene(7).objects == kitchen.sample_scene(7).objects  # the same draw per seed
    for text, fragment in (("extends: kitchenn\n", "Did you mean 'kitchen'?"),
                           ("extends: scene.yaml\n", "a cycle"), ("extends: [kitchen]\n", "a domain name")):
        with pytest.raises(ConfigError, match=fragment) as err:
            load_domain(_scene_file(tmp_path, text))
        assert "field 'extends'" in str(err.value)


def test_the_initial_state_is_drawn_per_seed_reproducibly_within_its_range():
    domain = load_domain("kitchen_open")
    draws = [domain.sample_scene(seed).initial for seed in SEEDS]
    assert draws == [domain.sample_scene(seed).initial for seed in SEEDS]
    assert all(0.85 <= f <= 1.0 for d in draws for f in d.values()) and len({d["door1"] for d in draws}) == 4
    assert load_domain("kitchen").sample_scene(0).initial_positions() == {}  # default: closed


def test_the_world_starts_and_resets_in_the_scenes_initial_state_and_the_parts_stay_put():
    for seed in SEEDS:
        with World.from_domain("kitchen_open", seed=seed) as world:
            expected = world.scene.initial_positions()
            start = {n: world.object_joint_state(n)[0] for n in expected}
            assert start == pytest.approx(expected, abs=1e-9)
            world.step_physics(int(REST_S * world.config.physics_hz))
            for name, (_, part) in world.scene.parts.items():
                drift = abs(world.object_joint_state(name)[0] - start[name]) / abs(part.open - part.closed)
                assert drift < MAX_DRIFT, (seed, name, drift)
            world.set_object_joint("drawer1", 0.0)
            world.reset()
            assert world.object_joint_state("drawer1")[0] == pytest.approx(expected["drawer1"], abs=1e-9)
            other = world.reset(seed=seed + 10)
            assert world.object_joint_state("door1")[0] == pytest.approx(other.initial_positions()["door1"])


@pytest.mark.parametrize(("initial", "overlap"), [("{drawer1: 0.9}", True), ("{drawer1: 0.9, door1: 0.6}", True),
                                                  ("{drawer1: 0.9, door1: 0.8}", False)])
def test_an_initial_state_whose_parts_intersect_is_refused(tmp_path, initial, overlap):
    """A drawer open through the closed (or half-open) door: the physics would fling the parts apart."""
    path = _scene_file(tmp_path, f"extends: kitchen\ninitial: {initial}\n")
    if overlap:
        with pytest.raises(ConfigError, match=r"field 'initial': in the scene of seed 0 .* overlap by \d+ mm"):
            World.from_domain(load_domain(path), seed=0)
    else:
        World.from_domain(load_domain(path), seed=0).close()


def test_closing_the_open_kitchen_is_refused_without_close_skills(capsys, tmp_path):
    """A library of the opening skills only: no skill adds (closed door1), so nothing runs."""
    for name in ("open_door", "open_drawer"):
        shutil.copytree(data_dir("skills") / name, tmp_path / "skills" / name)
    assert_refused(capsys, "plan", "--domain", "kitchen_open", "--goal", "(closed door1)",
                   "--no-default-skills", "--skills", str(tmp_path / "skills"), fragments=("adds (closed door1)",))


def test_closing_the_open_kitchen_plans_the_drawer_then_the_door(capsys):
    code, out, err = run_cli(capsys, "plan", "--domain", "kitchen_open", "--goal", "(closed door1)")
    assert (code, out) == (0, "close_drawer drawer1 door1\nclose_door door1\n"), err


@pytest.mark.slow
def test_the_open_kitchen_closes_with_the_shipped_skills(capsys):
    """The shipped close skills: the open drawer is in the door's way, so it is shut first, then the
    door (started anywhere in 0.85-1.0 of its travel), in two scenes."""
    code, out, err = run_cli(capsys, "evaluate", "--domain", "kitchen_open", "--goal", "(closed door1)",
                             "--scenes", "2", "--seed", "0", "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["success_rate"] == 1.0, result["failures"]
    assert result["runs_with_unexpected_contacts"] == 0


def test_a_goal_the_initial_state_satisfies_runs_zero_steps(capsys, tmp_path):
    """With no skills at all: only a run that starts open can reach the goal."""
    (tmp_path / "no_skills").mkdir()
    code, out, err = run_cli(capsys, "run", "--domain", "kitchen_open", "--goal", "(and (open drawer1) (open door1))",
                             "--out", str(tmp_path / "run"), "--no-default-skills",
                             "--skills", str(tmp_path / "no_skills"))
    assert code == 0, err
    assert "the goal already holds (0 steps)" in out and "goal reached" in out
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    assert report["plan"] == [] and report["steps"] == [] and report["success"]


def test_evaluate_starts_every_scene_in_its_initial_state(capsys, tmp_path):
    code, out, err = run_cli(capsys, "evaluate", "--domain", "kitchen_open", "--goal", "(open drawer1)",  # no skills:
                             "--scenes", "2", "--json", "--no-default-skills", "--skills", str(tmp_path))  # starts open
    assert code == 0, err
    result = json.loads(out)
    assert result["success_rate"] == 1.0 and result["scenes"] == 2


def test_a_domain_of_the_users_own_starts_in_its_initial_state(capsys, tmp_path, monkeypatch):
    """The kitchen itself told to start with the door open: plan now needs only the drawer."""
    data = own_data_folder(tmp_path, monkeypatch)
    with (data / "domains" / "kitchen" / "scene.yaml").open("a") as f:
        f.write("initial: {door1: 0.9}\n")
    code, out, err = run_cli(capsys, "plan", "--domain", "kitchen", "--goal", "(open drawer1)")
    assert (code, out) == (0, "open_drawer drawer1\n"), err


def test_training_episodes_start_in_the_scenes_initial_state_unless_the_task_presets_the_part(tmp_path, monkeypatch):
    """The env resets the world from the domain's scene file: its ``initial`` applies to every episode
    (the lever starts 0.3 of the way); a part the definition's ``setup`` names is put in its predicate's
    band over it (the door, in the middle of ``open``)."""
    from cip_tamp.learning.envs import CipEnv
    from cip_tamp.learning.tasks import task

    data = own_data_folder(tmp_path, monkeypatch)
    for domain, initial in (("lever", "lever1: 0.3"), ("kitchen", "door1: 0.3")):
        with (data / "domains" / domain / "scene.yaml").open("a") as f:
            f.write(f"initial: {{{initial}}}\n")
    door_setup = dict(task("open_drawer").setup)["door1"]
    for task_name, part, fraction in (("lever", "lever1", 0.3), ("open_drawer", "door1", door_setup)):
        env = CipEnv(task_name, "e2e")
        try:
            env.reset(seed=1)
            _, pt = env.world.scene.part(part)
            assert pt.opening(env.world.object_joint_state(part)[0]) == pytest.approx(fraction)
        finally:
            env.close()


def test_a_door_started_inside_its_catch_angle_is_pulled_shut(tmp_path):
    """What docs/scenes.md warns of: the catch acts within 3 deg of closed, so 0.02 (2.1 deg) does not stay."""
    with World.from_domain(load_domain(_scene_file(tmp_path, "extends: kitchen\ninitial: {door1: 0.02}\n"))) as world:
        _, door = world.scene.part("door1")
        assert door.opening(world.object_joint_state("door1")[0]) == pytest.approx(0.02)
        world.step_physics(int(REST_S * world.config.physics_hz))
        assert door.opening(world.object_joint_state("door1")[0]) == pytest.approx(0.0, abs=1e-3)


def _fraction(part, q: float) -> float:
    return (q - part.closed) / (part.open - part.closed)


def test_the_varied_open_kitchen_starts_open_on_either_hinge_and_closes_the_drawer_first():
    """``domains/kitchen_open_varied``: kitchen_train_wide's cabinet (either hinge, wide placement) starting
    open -- both hinge sides among a few seeds, door and drawer inside their open ranges, no clash, and the
    plan the drawer first (it sticks out into the door's way)."""
    from cip_tamp.cli.goal_args import plan_in_reset_scene
    from cip_tamp.scene.clearance import clashes
    from cip_tamp.scene.part_frame import part_frame
    from cip_tamp.tamp.goals import parse_goal
    from cip_tamp.tamp.library import SkillLibrary

    plan = plan_in_reset_scene("kitchen_open_varied", parse_goal("(closed door1)"), SkillLibrary.load(), 0)
    assert [str(s) for s in plan.steps] == ["close_drawer drawer1 door1", "close_door door1"]
    domain, sides = load_domain("kitchen_open_varied"), set()
    for seed in range(6):
        scene = domain.sample_scene(seed)
        obj, door = scene.part("door1")
        sides.add(part_frame(obj, door).handedness)
        fractions = {name: _fraction(scene.part(name)[1], q) for name, q in scene.initial_positions().items()}
        assert 0.8 <= fractions["door1"] <= 0.9 and 0.85 <= fractions["drawer1"] <= 1.0, (seed, fractions)
        assert clashes(scene) == [], seed
    assert sides == {-1, 1}
