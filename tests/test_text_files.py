"""Data files that cannot be read as UTF-8 text (scene.yaml, predicates.yaml, domain.pddl, skill.yaml, a
problem file) or a folder given as a file: one line naming the file, exit code 2 -- never a traceback."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from cli_fixtures import assert_refused, own_data_folder

from cip_tamp.paths import data_root

KITCHEN_GOAL = ("--domain", "kitchen", "--goal", "(open drawer1)")


@pytest.fixture()
def data(tmp_path, monkeypatch) -> Path:
    return own_data_folder(tmp_path, monkeypatch)


def _append_latin1(path: Path) -> None:
    path.write_bytes(path.read_bytes() + "# café\n".encode("latin-1"))  # a lone 0xe9 is not UTF-8


@pytest.mark.parametrize("name", ["scene.yaml", "predicates.yaml", "domain.pddl"])
def test_a_non_utf8_domain_file_names_the_file(name, data, capsys):
    path = data / "domains" / "kitchen" / name
    _append_latin1(path)
    line = path.read_bytes().count(b"\n")
    assert_refused(capsys, "plan", *KITCHEN_GOAL,
                   fragments=(f"{path}: not UTF-8 text (byte 0xe9 on line {line}); save it as UTF-8",))


def test_a_non_utf8_skill_yaml_names_the_file(tmp_path, capsys):
    skill = tmp_path / "open_door"
    shutil.copytree(data_root() / "skills" / "open_door", skill)
    _append_latin1(skill / "skill.yaml")
    assert_refused(capsys, "skills", "validate", str(skill),
                   fragments=(f"{skill / 'skill.yaml'}: not UTF-8",))


def test_a_non_utf8_problem_file_names_the_file(tmp_path, capsys):
    problem = tmp_path / "p.pddl"
    problem.write_bytes(b"(define (problem p) (:domain kitchen) (:goal (open door1)))\n")
    _append_latin1(problem)
    assert_refused(capsys, "plan", "--problem", str(problem), fragments=(f"{problem}: not UTF-8 text",))


def test_a_folder_given_as_the_problem_file_is_one_line(tmp_path, capsys):
    assert_refused(capsys, "plan", "--problem", str(tmp_path),
                   fragments=(f"{tmp_path}: is a folder, not a problem file",))
