"""The skill library on disk stays safe: what register replaces, copies and refuses, streamed hashing,
racing registers, the umask, and ``skills list --json``; driven through the real CLI where a user would."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from skill_fixtures import open_door, spec, write_skill

from cip_tamp.atomic import write_bytes
from cip_tamp.cip import SkillFileError, load_skill, save_skill
from cip_tamp.cip.skill_file import verify_skill
from cip_tamp.errors import CipTampError, ConfigError
from cip_tamp.tamp import DuplicateSkillError, SkillLibrary

LISTED = ["initiation.json", "policy.safetensors", "skill.yaml"]


def _cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], capture_output=True, text=True,
                          check=False, env={**os.environ, **(env or {})})


def _refused(out: subprocess.CompletedProcess, *fragments: str) -> None:
    """Exit 2 with exactly one line on stderr, no traceback, naming every fragment."""
    assert out.returncode == 2, out.stderr
    assert out.stderr.count("\n") == 1 and "Traceback" not in out.stderr, out.stderr
    for fragment in fragments:
        assert fragment in out.stderr, out.stderr


def _edit_yaml(folder: Path, edit) -> None:
    data = yaml.safe_load((folder / "skill.yaml").read_text())
    edit(data)
    (folder / "skill.yaml").write_text(yaml.safe_dump(data, sort_keys=False))


# --- --replace replaces only a skill folder of that skill -------------------------------------------


def test_replace_never_deletes_a_folder_that_is_not_that_skill(tmp_path):
    library = tmp_path / "skills"
    write_skill(library / "paper", open_door())  # a sub-library folder, as skills/paper/ is
    source = write_skill(tmp_path / "src", spec("paper", "door"))
    _refused(_cli("skills", "--skills", str(library), "register", str(source), "--replace"),
             f"{library / 'paper'} exists and is not the skill 'paper' (no skill.yaml in it)")
    with pytest.raises(CipTampError, match="is not the skill 'paper'"):  # not "already exists": it does not
        SkillLibrary.load(library).install(source)
    assert load_skill(library / "paper" / "open_door").spec.name == "open_door"
    assert sorted(p.name for p in library.iterdir()) == ["paper"]  # no temp folders left


def test_replace_refuses_a_folder_holding_another_skill(tmp_path):
    library = tmp_path / "skills"
    save_skill(library / "paper", open_door())  # skills/paper/skill.yaml says open_door
    source = write_skill(tmp_path / "src", spec("paper", "door"))
    with pytest.raises(CipTampError, match=r"is not the skill 'paper' \(its skill.yaml is skill 'open_door'\)"):
        SkillLibrary.load(library).install(source, replace=True)
    assert load_skill(library / "paper").spec.name == "open_door"


def test_replace_swaps_a_registered_skill_and_the_cli_names_the_option(tmp_path):
    library = tmp_path / "skills"
    write_skill(library, open_door())
    newer = tmp_path / "src" / "open_door"
    save_skill(newer, dataclasses.replace(open_door(), version=2))
    out = _cli("skills", "--skills", str(library), "register", str(newer))
    _refused(out, "skill 'open_door' is already registered", "--replace")
    assert "replace=True" not in out.stderr
    with pytest.raises(DuplicateSkillError, match=r"replace=True"):  # the Python API names its argument
        SkillLibrary.load(library).install(newer)
    assert SkillLibrary.load(library).install(newer, replace=True).spec.version == 2
    assert load_skill(library / "open_door").spec.version == 2
    assert sorted(p.name for p in library.iterdir()) == ["open_door"]


def test_a_skill_name_cannot_escape_the_library(tmp_path):
    source = write_skill(tmp_path / "src", open_door())
    _edit_yaml(source, lambda d: d.update(name="../escaped"))
    with pytest.raises(ConfigError, match="field 'name'"):
        SkillLibrary.load(tmp_path / "skills").install(source)
    assert not (tmp_path / "escaped").exists() and not (tmp_path / "skills").exists()


def test_loading_a_library_skips_an_install_in_progress(tmp_path):
    library = tmp_path / "skills"
    write_skill(library, open_door())
    half = write_skill(tmp_path / "other", spec("push_door", "door")).rename(library / ".push_door.x1y2.tmp")
    (half / "policy.safetensors").unlink()  # still being filled by a register in another process
    assert SkillLibrary.load(library).names() == ["open_door"]


# --- register copies exactly the listed files, no symlinks, nothing over the size cap ----------------


def test_register_copies_only_skill_yaml_and_the_files_it_lists(tmp_path):
    source = write_skill(tmp_path / "src", open_door())
    (source / "notes.txt").write_text("private notes")
    (source / "cache").mkdir()
    with open(source / "cache" / "big.bin", "wb") as f:  # sparse: no disk, but copytree would fill it
        f.truncate(64 * 2**20)
    installed = SkillLibrary.load(tmp_path / "skills").install(source)
    assert installed.root == tmp_path / "skills" / "open_door" and installed.weights is not None
    assert sorted(p.name for p in installed.root.iterdir()) == LISTED


@pytest.mark.parametrize("where", ["unlisted", "listed"])
def test_register_refuses_a_symlink_in_the_skill_folder(tmp_path, where):
    secret = tmp_path / "secret.txt"
    secret.write_text("outside the skill folder")
    source = write_skill(tmp_path / "src", open_door())
    if where == "unlisted":
        (source / "readme.txt").symlink_to(secret)
    else:  # the policy moved out and linked back in: the hash still matches
        outside = tmp_path / "policy.safetensors"
        (source / "policy.safetensors").rename(outside)
        (source / "policy.safetensors").symlink_to(outside)
    name = "readme.txt" if where == "unlisted" else "policy.safetensors"
    with pytest.raises(SkillFileError, match=f"{name}: is a symlink"):
        SkillLibrary.load(tmp_path / "skills").install(source)
    assert not (tmp_path / "skills" / "open_door").exists()


def test_a_file_over_the_size_cap_is_refused_before_it_is_read(tmp_path, monkeypatch):
    source = write_skill(tmp_path / "src", open_door())
    with open(source / "initiation.json", "ab") as f:  # 4 MiB sparse, hash in skill.yaml now wrong
        f.truncate(4 * 2**20)
    out = _cli("skills", "validate", str(source), env={"CIP_TAMP_MAX_SKILL_FILE_MB": "1"})
    _refused(out, "initiation.json", "over the 1 MiB", "CIP_TAMP_MAX_SKILL_FILE_MB")
    monkeypatch.setenv("CIP_TAMP_MAX_SKILL_FILE_MB", "lots")
    with pytest.raises(CipTampError, match="CIP_TAMP_MAX_SKILL_FILE_MB='lots': expected a whole number of MiB"):
        load_skill(source)


# --- validate: size against the shapes first, then a streamed hash -----------------------------------


def test_a_policy_whose_size_does_not_match_the_shapes_is_refused_before_hashing(tmp_path):
    source = write_skill(tmp_path / "src", open_door())
    expected = (source / "policy.safetensors").stat().st_size
    with open(source / "policy.safetensors", "ab") as f:
        f.write(b"\0" * 16)
    with pytest.raises(SkillFileError, match=f"policy.safetensors: is {expected + 16} bytes, .* make a {expected} bytes"):
        verify_skill(source)


def _sparse_policy(folder: Path, floats: int) -> None:
    """A valid safetensors file with one F32 tensor of ``floats`` zeros, written sparse (no disk)."""
    header = json.dumps({"w": {"dtype": "F32", "shape": [floats], "data_offsets": [0, 4 * floats]}}).encode()
    header += b" " * (-len(header) % 8)
    path = folder / "policy.safetensors"
    with open(path, "wb") as f:
        f.write(len(header).to_bytes(8, "little") + header)
        f.truncate(8 + len(header) + 4 * floats)
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(2**20):
            digest.update(chunk)
    _edit_yaml(folder, lambda d: d["files"]["policy"].update(sha256=digest.hexdigest(), tensors={"w": [floats]}))


_PEAK_RSS = ("import resource, runpy, sys\nsys.argv = ['cip-tamp', *sys.argv[1:]]\ntry:\n"
             "    runpy.run_module('cip_tamp.cli.main', run_name='__main__')\nfinally:\n"
             "    print('peak_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n")


def _validate_peak_mb(*folders: Path) -> list[float]:
    """Each folder's ``skills validate`` peak RSS in MiB (the runs go in parallel)."""
    runs = [subprocess.Popen([sys.executable, "-c", _PEAK_RSS, "skills", "validate", str(folder)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for folder in folders]
    peaks = []
    for run in runs:
        out, err = run.communicate()
        assert run.returncode == 0 and out.startswith("ok: "), err
        peaks.append(int(err.split("peak_kb")[-1]) / 1024)
    return peaks


def test_validate_hashes_a_large_policy_without_reading_it_into_memory(tmp_path):
    small = write_skill(tmp_path / "small", open_door())
    large = write_skill(tmp_path / "large", open_door())
    _sparse_policy(large, 32 * 2**20)  # 128 MiB of weights
    large_mb, small_mb = _validate_peak_mb(large, small)
    assert large_mb - small_mb < 40


# --- two registers of one name at once --------------------------------------------------------------


@pytest.mark.slow
def test_racing_registers_of_one_skill_one_wins_the_other_gets_one_line(tmp_path):
    source = write_skill(tmp_path / "src", open_door())
    library = tmp_path / "skills"
    library.mkdir()
    cmd = [sys.executable, "-m", "cip_tamp.cli.main", "skills", "--skills", str(library), "register", str(source)]
    racers = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    results = [(p.wait(), p.stderr.read()) for p in racers]
    assert sorted(code for code, _ in results) == [0, 2], results
    for code, err in results:
        if code == 2:
            assert err.count("\n") == 1 and "skill 'open_door'" in err and "--replace" in err, err
    assert sorted(p.name for p in library.iterdir()) == ["open_door"]
    assert load_skill(library / "open_door").spec.name == "open_door"


# --- files and folders honour the umask -------------------------------------------------------------


@pytest.mark.parametrize(("umask", "file_mode", "dir_mode"), [
    pytest.param(0o022, 0o644, 0o755, id="umask022"), pytest.param(0o077, 0o600, 0o700, id="umask077")])
def test_written_files_and_folders_honour_the_umask(tmp_path, umask, file_mode, dir_mode):
    old = os.umask(umask)
    try:
        write_bytes(tmp_path / "report.json", b"{}")
        path = write_skill(tmp_path / "skills", open_door())
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "report.json").stat().st_mode) == file_mode
    assert stat.S_IMODE(path.stat().st_mode) == dir_mode
    assert {stat.S_IMODE(p.stat().st_mode) for p in path.iterdir()} == {file_mode}


# --- skills list --json -----------------------------------------------------------------------------


def test_skills_list_json(tmp_path):
    library = tmp_path / "skills"
    write_skill(library, open_door())
    save_skill(library / "push_door", spec("push_door", "door"))
    out = _cli("skills", "--no-default-skills", "--skills", str(library), "list", "--json")
    assert out.returncode == 0, out.stderr
    rows = json.loads(out.stdout)
    assert [r["name"] for r in rows] == ["open_door", "push_door"]
    door, push = rows
    assert door["version"] == 1 and door["object_type"] == "door" and door["parameters"] == {"o": "door"}
    assert door["tensors"] == 6 and door["policy"] == "policy.safetensors"
    assert door["path"] == str(library / "open_door")
    assert push["tensors"] == 0 and push["policy"] is None and push["shadowed_by"] is None
