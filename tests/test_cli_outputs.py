"""Output paths are checked before any work starts (one line, exit code 2), and the commands that write
an image say which file they wrote."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from cli_fixtures import assert_refused, run_cli
from test_learning_plot import fake_run

from cip_tamp.cli.outputs import image_output, output_folder
from cip_tamp.errors import CipTampError

KITCHEN_GOAL = ("--domain", "kitchen", "--goal", "(open drawer1)")
COMMANDS = {  # a command and its options up to --out, each a quick one
    "run": ("run", *KITCHEN_GOAL),
    "demo": ("demo", "--no-record"),
    "train": ("train", "--task", "slide", "--episodes", "1"),
    "sweep": ("sweep", "--tasks", "slide", "--ablations", "cip", "--seeds", "1", "--episodes", "1"),
    "grasps": ("grasps", "--domain", "door", "--trials", "1"),
}


def test_run_into_an_unwritable_folder_is_refused_before_the_simulator_starts():
    """The whole command as a user starts it: refused in one line before the plan is executed (before
    the check, the run went to the end and its report was lost to a traceback)."""
    out = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *COMMANDS["run"], "--out", "/proc/x"],
                         capture_output=True, text=True, check=False, timeout=120)
    assert out.returncode == 2 and out.stdout == "" and out.stderr.count("\n") == 1
    assert out.stderr.startswith("cip-tamp run: error: --out /proc/x: cannot write in /proc (")
    assert out.stderr.endswith("); give a folder you can write to\n")


@pytest.mark.parametrize("name", ["run", "demo", "train", "sweep"])
def test_an_unwritable_output_folder_is_refused_before_the_work(name, capsys):
    assert_refused(capsys, *COMMANDS[name], "--out", "/proc/x",
                   fragments=("--out /proc/x", "cannot write in /proc"))


@pytest.mark.parametrize("name", ["run", "demo", "train", "sweep"])
def test_an_existing_file_as_the_output_folder_is_refused_and_kept(name, tmp_path, capsys):
    target = tmp_path / "results"
    target.write_text("keep me")
    assert_refused(capsys, *COMMANDS[name], "--out", str(target),
                   fragments=(f"--out {target}: is a file, not a folder",))
    assert target.read_text() == "keep me"


def test_a_folder_below_a_file_is_refused(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    assert_refused(capsys, *COMMANDS["run"], "--out", str(tmp_path / "f" / "run"),
                   fragments=(f"{tmp_path / 'f'} is a file, not a folder",))


def test_train_checks_its_skill_out_too(tmp_path, capsys):
    assert_refused(capsys, *COMMANDS["train"], "--out", str(tmp_path / "run"), "--skill-out", "/proc/skill",
                   fragments=("--skill-out /proc/skill", "cannot write in /proc"))
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("args", [
    ("plot", "RUNS", "--out", "/proc/x.png"),
    (*COMMANDS["grasps"], "--out", "/proc/x.png"),
])
def test_an_unwritable_image_is_refused_before_the_work(args, tmp_path, capsys):
    fake_run(tmp_path / "door-cip-0", "door", "cip", 0, [0.5, 1.0])
    assert_refused(capsys, *(str(tmp_path) if a == "RUNS" else a for a in args),
                   fragments=("--out /proc/x.png: cannot write in /proc",))


def test_an_image_format_matplotlib_cannot_write_is_refused(tmp_path, capsys):
    fake_run(tmp_path / "door-cip-0", "door", "cip", 0, [0.5, 1.0])
    assert_refused(capsys, "plot", str(tmp_path), "--out", str(tmp_path / "curves.v2"),
                   fragments=("matplotlib cannot write '.v2' images", ".png"))


@pytest.mark.parametrize("out, written", [("DIR", "DIR/curves.png"), ("curves", "curves.png"),
                                          ("c.svg", "c.svg")])
def test_plot_writes_and_prints_the_file_it_wrote(out, written, tmp_path, capsys):
    runs, folder = tmp_path / "runs", tmp_path / "DIR"
    fake_run(runs / "door-cip-0", "door", "cip", 0, [0.5, 1.0])
    folder.mkdir()
    code, stdout, err = run_cli(capsys, "plot", str(runs), "--out", str(tmp_path / out))
    assert code == 0, err
    assert stdout.rstrip().endswith(f"-> {tmp_path / written}")
    assert (tmp_path / written).is_file() and sorted(p.name for p in folder.iterdir()) == (
        ["curves.png"] if out == "DIR" else [])


def test_grasps_into_a_folder_writes_and_prints_grasps_png(tmp_path, capsys):
    code, out, err = run_cli(capsys, *COMMANDS["grasps"], "--out", str(tmp_path))
    assert code == 0, err
    assert out.rstrip().endswith(f"wrote {tmp_path / 'grasps.png'}")
    assert (tmp_path / "grasps.png").stat().st_size > 1000 and not Path(f"{tmp_path}.png").exists()


def test_output_checks_leave_nothing_behind(tmp_path):
    """The probe that proves a folder writable leaves no file and creates no folder."""
    assert output_folder(tmp_path / "a" / "b") == tmp_path / "a" / "b"
    assert image_output(tmp_path, "curves.png") == tmp_path / "curves.png"
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "x" / "curves.png").mkdir(parents=True)
    with pytest.raises(CipTampError, match="curves.png: is a folder, not a file"):
        image_output(tmp_path / "x", "curves.png")
