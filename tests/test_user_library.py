"""The user's own skill library outside the package: where it is, what ``skills register`` writes into,
how the libraries stack (shipped < user < each ``--skills DIR``) and what a user is told when a skill of
theirs hides one below it."""

from __future__ import annotations

import dataclasses
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from cli_fixtures import assert_refused, run_cli
from skill_fixtures import open_door, spec, write_skill

from cip_tamp.paths import data_dir, user_skills_dir
from cip_tamp.tamp import DuplicateSkillError, SkillLibrary

SHIPPED = data_dir("skills")
KITCHEN_PLAN = ("plan", "--domain", "kitchen", "--goal", "(open drawer1)")


def _cli(*args: str) -> subprocess.CompletedProcess:
    """``cip-tamp ARGS`` as a user starts it, in the test's environment (its CIP_TAMP_SKILLS)."""
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], capture_output=True, text=True,
                          check=False, timeout=120)


def _lone_drawer_skill(folder: Path, version: int = 1) -> Path:
    """An ``open_drawer`` that does not need the door open: a plan with it is one step, not two, so a
    plan shows whose ``open_drawer`` the planner used."""
    drawer = spec("open_drawer", "drawer", ("(not (open ?o))",))
    return write_skill(folder, dataclasses.replace(drawer, version=version))


def _tree(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in sorted(folder.rglob("*"))}


# --- where the user library is ------------------------------------------------------------------------


def test_the_user_library_is_the_env_var_then_xdg_then_home(monkeypatch, tmp_path):
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("CIP_TAMP_SKILLS", str(tmp_path / "mine"))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    assert user_skills_dir() == tmp_path / "mine"
    monkeypatch.setenv("CIP_TAMP_SKILLS", "")  # set but empty: as if unset
    assert user_skills_dir() == tmp_path / "xdg" / "cip-tamp" / "skills"
    monkeypatch.setenv("XDG_DATA_HOME", "relative/data")  # the XDG spec: a relative path is ignored
    assert user_skills_dir() == tmp_path / "home" / ".local" / "share" / "cip-tamp" / "skills"
    monkeypatch.delenv("XDG_DATA_HOME")
    monkeypatch.delenv("CIP_TAMP_SKILLS")
    assert user_skills_dir() == tmp_path / "home" / ".local" / "share" / "cip-tamp" / "skills"
    monkeypatch.setenv("CIP_TAMP_SKILLS", "~/lib")
    assert user_skills_dir() == tmp_path / "home" / "lib"


def test_tests_and_their_subprocesses_never_see_the_real_home_library(user_skills, tmp_path_factory):
    assert os.environ["CIP_TAMP_SKILLS"] == str(user_skills) and user_skills_dir() == user_skills
    assert user_skills.is_relative_to(tmp_path_factory.getbasetemp())
    script = "from cip_tamp.paths import user_skills_dir; print(user_skills_dir())"
    seen = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout.strip()
    assert seen == str(user_skills)


def test_a_missing_user_library_is_empty_not_an_error(user_skills):
    assert not user_skills.exists()
    library = SkillLibrary.load()
    assert library.folders == (SHIPPED, user_skills) and library.folder == user_skills
    assert library.names() == SkillLibrary.load(SHIPPED).names() and library.shadowed == ()


# --- register writes into the user library, never into the shipped one ---------------------------------


def test_register_goes_to_the_user_library_and_leaves_the_shipped_one_alone(capsys, tmp_path, user_skills):
    before = _tree(SHIPPED)
    source = write_skill(tmp_path / "run", spec("push_drawer", "drawer"))
    old = os.umask(0o027)
    try:
        code, out, err = run_cli(capsys, "skills", "register", str(source))
    finally:
        os.umask(old)
    assert code == 0, err
    assert out == f"registered push_drawer v1 in {user_skills}\n" and err == ""
    assert (user_skills / "push_drawer" / "skill.yaml").is_file()
    assert stat.S_IMODE(user_skills.stat().st_mode) == 0o750  # created on first register, as mkdir would
    assert _tree(SHIPPED) == before
    assert "push_drawer" in SkillLibrary.load() and "push_drawer" not in SkillLibrary.load(SHIPPED)


def test_register_with_skills_dir_writes_there(capsys, tmp_path, user_skills):
    source = write_skill(tmp_path / "run", spec("push_drawer", "drawer"))
    code, out, err = run_cli(capsys, "skills", "--skills", str(tmp_path / "lab"), "register", str(source))
    assert code == 0 and out == f"registered push_drawer v1 in {tmp_path / 'lab'}\n", err
    assert (tmp_path / "lab" / "push_drawer").is_dir() and not user_skills.exists()


# --- a user's skill wins over the shipped one of its name, with one notice --------------------------------


def test_a_user_skill_overrides_the_shipped_one_in_list_and_plan(tmp_path, user_skills):
    assert _cli(*KITCHEN_PLAN).stdout.splitlines() == ["open_door door1", "open_drawer drawer1"]
    registered = _cli("skills", "register", str(_lone_drawer_skill(tmp_path / "run", version=7)))
    assert registered.returncode == 0, registered.stderr  # no --replace: nothing is replaced, only hidden
    notice = (f"cip-tamp: skill open_drawer from {user_skills} overrides the shipped one in {SHIPPED}\n")
    assert registered.stderr == notice

    listed = _cli("skills", "list")
    assert listed.returncode == 0 and listed.stderr == notice
    drawers = [line for line in listed.stdout.splitlines() if line.startswith("open_drawer")]
    assert len(drawers) == 2 and "v7" in drawers[0] and str(user_skills) in drawers[0]
    assert "shadowed" not in drawers[0] and f"{SHIPPED}  (shadowed by {user_skills})" in drawers[1]
    rows = json.loads(_cli("skills", "list", "--json").stdout)
    by_path = {r["path"]: r for r in rows if r["name"] == "open_drawer"}
    assert by_path[str(user_skills / "open_drawer")]["shadowed_by"] is None
    assert by_path[str(SHIPPED / "open_drawer")]["shadowed_by"] == str(user_skills / "open_drawer")

    planned = _cli(*KITCHEN_PLAN)
    assert planned.returncode == 0 and planned.stdout.splitlines() == ["open_drawer drawer1"]
    assert planned.stderr.startswith(notice) and planned.stderr.count("overrides") == 1


def test_skills_dirs_stack_in_the_order_given(capsys, tmp_path):
    low, high = _lone_drawer_skill(tmp_path / "a", 2).parent, _lone_drawer_skill(tmp_path / "b", 3).parent
    for order, winner in (((low, high), high), ((high, low), low)):
        args = [a for folder in order for a in ("--skills", str(folder))]
        code, out, err = run_cli(capsys, "skills", *args, "list", "--json")
        assert code == 0, err
        active = [r for r in json.loads(out) if r["name"] == "open_drawer" and r["shadowed_by"] is None]
        assert [r["path"] for r in active] == [str(winner / "open_drawer")]
        assert err.count("overrides") == 2 and f"open_drawer from {winner} overrides the one in" in err
    code, out, err = run_cli(capsys, *KITCHEN_PLAN, "--skills", str(low), "--skills", str(high))
    assert code == 0 and out == "open_drawer drawer1\n", err


def test_no_default_skills_uses_only_the_named_folders(capsys, tmp_path):
    lab = _lone_drawer_skill(tmp_path / "lab").parent
    code, out, err = run_cli(capsys, "skills", "--no-default-skills", "--skills", str(lab), "list")
    assert code == 0 and err == "" and [line.split()[0] for line in out.splitlines()] == ["open_drawer"]
    assert_refused(capsys, "plan", "--domain", "kitchen", "--goal", "(open door1)", "--no-default-skills",
                   "--skills", str(lab), fragments=("missing skill",))


# --- a --skills folder that is not there is bad input -------------------------------------------------


@pytest.mark.parametrize("command", [KITCHEN_PLAN, ("skills",), ("evaluate", "--domain", "kitchen", "--goal",
                                                                 "(open drawer1)", "--scenes", "2")])
def test_a_missing_skills_folder_is_one_line_exit_2(capsys, tmp_path, command):
    tail = ("list",) if command == ("skills",) else ()
    assert_refused(capsys, *command, "--skills", str(tmp_path / "nosuch"), *tail,
                   fragments=(f"--skills {tmp_path / 'nosuch'}: no such folder",))
    (tmp_path / "file").write_text("not a folder")
    assert_refused(capsys, *command, "--skills", str(tmp_path / "file"), *tail,
                   fragments=(f"--skills {tmp_path / 'file'}: not a folder",))


def test_run_refuses_a_missing_skills_folder_before_any_work(capsys, tmp_path):
    assert_refused(capsys, "run", "--domain", "kitchen", "--goal", "(open drawer1)", "--out",
                   str(tmp_path / "o"), "--skills", str(tmp_path / "nosuch"), fragments=("no such folder",))
    assert_refused(capsys, "demo", "--out", str(tmp_path / "o"), "--skills", str(tmp_path / "nosuch"),
                   fragments=("no such folder",))
    assert not (tmp_path / "o").exists()


# --- the Python API ---------------------------------------------------------------------------------------


def test_layered_stacks_folders_and_installs_into_the_last(tmp_path):
    low = write_skill(tmp_path / "low", open_door()).parent
    write_skill(low, spec("push_door", "door"))
    high = tmp_path / "high"  # not there yet: empty, and created by the first install
    library = SkillLibrary.layered([low, high, low])  # a folder named twice counts at its last place
    assert library.folders == (high, low) and library.folder == low and library.shadowed == ()
    library = SkillLibrary.layered([low, high])
    installed = library.install(write_skill(tmp_path / "src", open_door(), seed=3))
    assert installed.root == high / "open_door" and library.get("open_door") is installed
    [hidden] = library.shadowed
    assert (hidden.skill.root, hidden.folder, hidden.by) == (low / "open_door", low, high)
    assert hidden.notice() == f"skill open_door from {high} overrides the one in {low}"
    with pytest.raises(DuplicateSkillError, match="is already registered"):
        SkillLibrary.layered([low, high]).install(tmp_path / "src" / "open_door")
    assert SkillLibrary.layered([low, high]).get("push_door").root == low / "push_door"


def test_two_skills_of_one_name_in_one_folder_stay_an_error(tmp_path):
    folder = tmp_path / "lib"
    write_skill(folder, open_door())
    write_skill(tmp_path / "other", open_door()).rename(folder / "open_door_copy")
    with pytest.raises(DuplicateSkillError, match="open_door"):
        SkillLibrary.layered([SHIPPED, folder])
