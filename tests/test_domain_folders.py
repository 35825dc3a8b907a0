"""``--domain PATH``: a domain folder the user made outside the package (a pip-installed user cannot write
into its ``domains/``), accepted wherever a domain name is. The folder is the tutorial's (step 1 of
docs/your-first-skill.md): the kitchen ``extends``-ed with a lever ``add_objects``-ed, a two-line
``domain.pddl`` that extends the kitchen's planning domain, and the lever's skill definition."""

from __future__ import annotations

import json

import pytest
from cli_fixtures import assert_refused, run_cli
from tutorial_doc import make_domain_folder

from cip_tamp.errors import CipTampError, ConfigError
from cip_tamp.scene import load_domain, load_planning_domain

KITCHEN_PLAN = ["open_door door1", "open_drawer drawer1"]


@pytest.fixture()
def folder(tmp_path):
    return make_domain_folder(tmp_path)


def test_a_user_folder_plans_with_the_shipped_skills_by_path_and_by_folder_name(folder, capsys, monkeypatch):
    code, out, err = run_cli(capsys, "plan", "--domain", str(folder), "--goal", "(open drawer1)", "--json")
    assert code == 0 and json.loads(out) == KITCHEN_PLAN, err
    monkeypatch.chdir(folder.parent)  # `--domain my_kitchen`: a folder here holding scene.yaml
    code, out, err = run_cli(capsys, "plan", "--domain", folder.name, "--goal", "(open drawer1)", "--json")
    assert code == 0 and json.loads(out) == KITCHEN_PLAN, err
    problem = folder.parent / "p.pddl"  # a problem file names the folder's domain by the folder's name
    problem.write_text(f"(define (problem p) (:domain {folder.name}) (:goal (open drawer1)))\n")
    code, out, err = run_cli(capsys, "plan", "--problem", str(problem), "--domain", f"./{folder.name}",
                             "--json")
    assert code == 0 and json.loads(out) == KITCHEN_PLAN, err


def test_the_lever_is_added_after_the_kitchen_objects_which_draw_as_in_the_kitchen(folder):
    mine, kitchen = load_domain(folder), load_domain("kitchen")
    assert [o.name for o in mine.objects] == ["cabinet1", "lever_base1"]
    for seed in (0, 5):
        assert mine.sample_scene(seed).objects[0] == kitchen.sample_scene(seed).objects[0]
    assert set(mine.sample_scene(0).parts) == {"door1", "drawer1", "lever1"}


def test_the_planning_domain_extends_the_kitchens(folder):
    mine, kitchen = load_planning_domain(folder), load_planning_domain("kitchen")
    assert mine.name == folder.name
    assert mine.types == {**kitchen.types, "lever": "articulated"}
    assert mine.predicates == kitchen.predicates and mine.tests == kitchen.tests


def test_a_user_folder_may_add_predicates_but_not_redeclare_the_bases(folder):
    (folder / "domain.pddl").write_text("(define (domain mine) (:types lever - articulated)\n"
                                        " (:predicates (pulled ?l - lever)))\n")
    with pytest.raises(ConfigError, match="pulled.*missing; declare how this predicate is grounded"):
        load_planning_domain(folder)
    (folder / "predicates.yaml").write_text("pulled: {joint: {at_least: 0.9}}\n")
    assert load_planning_domain(folder).tests["pulled"].joint.at_least == 0.9
    (folder / "domain.pddl").write_text("(define (domain mine) (:types lever - articulated)\n"
                                        " (:predicates (open ?l - lever)))\n")
    with pytest.raises(CipTampError, match="predicate 'open' differs from the one in the domain") as err:
        load_planning_domain(folder)
    assert "\n" not in str(err.value) and str(folder / "domain.pddl") in str(err.value)


def test_extends_finds_the_shipped_kitchen_whatever_folder_the_command_runs_in(folder, monkeypatch):
    decoy = folder.parent / "kitchen"
    decoy.mkdir()
    (decoy / "scene.yaml").write_text("name: decoy\nobjects: []\n")  # not even a valid scene
    monkeypatch.chdir(folder.parent)
    assert load_domain(folder).objects[0].name == "cabinet1"


def test_add_objects_needs_a_scene_to_add_to(tmp_path):
    (tmp_path / "scene.yaml").write_text("name: mine\nadd_objects: []\n")
    with pytest.raises(ConfigError, match="field 'add_objects'.*give 'extends: BASE' too"):
        load_domain(tmp_path)


@pytest.mark.parametrize("command", [
    ("plan", "--goal", "(open drawer1)"),
    ("run", "--goal", "(open drawer1)"),
    ("evaluate", "--goal", "(open drawer1)", "--scenes", "1"),
    ("train", "--skill", "pull_lever"),
    ("grasps",),
])
def test_a_domain_path_that_is_not_a_domain_folder_is_one_line(tmp_path, capsys, command):
    name, *rest = command
    out = ("--out", str(tmp_path / "out")) if name in ("run", "train") else ()
    missing = tmp_path / "no_such"
    assert_refused(capsys, name, "--domain", str(missing), *rest, *out,
                   fragments=(f"domain '{missing}': no such folder; give a shipped domain's name or",))
    assert_refused(capsys, name, "--domain", str(tmp_path), *rest, *out,
                   fragments=(f"domain '{tmp_path}': not a domain folder: it holds no scene.yaml",))
    assert not (tmp_path / "out").exists()


def test_train_names_the_skills_a_user_folder_defines(folder, capsys, tmp_path):
    assert_refused(capsys, "train", "--domain", str(folder), "--skill", "pull_levr",
                   "--out", str(tmp_path / "run"),
                   fragments=("unknown skill of domain", "'pull_levr'; known: pull_lever", "Did you mean"))
