"""The command line as a user meets it: help on every command, one-line errors with exit code 2."""

from __future__ import annotations

import subprocess
import sys

import pytest

from cip_tamp.cli.main import COMMANDS, main


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], capture_output=True, text=True, check=False)


def test_help_lists_every_command():
    out = _cli("--help")
    assert out.returncode == 0
    for name in COMMANDS:
        assert name in out.stdout


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_has_help(name, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([name, "--help"])
    assert exit_.value.code == 0
    assert "usage: cip-tamp" in capsys.readouterr().out


def test_unknown_benchmark_is_one_line_exit_2():
    out = _cli("bench", "nosuch")
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "unknown benchmark 'nosuch'" in out.stderr


def test_info_lists_robots():
    out = _cli("info")
    assert out.returncode == 0 and "panda" in out.stdout and "iiwa" in out.stdout


@pytest.mark.parametrize("args, message", [
    (("train", "--task", "door", "--demos", "-5"), "--demos: expected -1"),
    (("train", "--task", "door", "--td3-n-step", "0"), "--td3-n-step: expected at least 1"),
    (("train", "--task", "door", "--ucb-c", "-1"), "--ucb-c: expected a non-negative"),
    (("sweep", "--tasks", "door", "--td3-n-step", "0", "--dry-run"), "--td3-n-step: expected at least 1"),
    (("evaluate", "--domain", "kitchen", "--goal", "(open drawer1)", "--max-grasps", "0"), "--max-grasps: expected at least 1"),
])
def test_an_option_value_out_of_range_is_one_line_exit_2(args, message, tmp_path):
    out = _cli(*args, "--out", str(tmp_path / "x")) if args[0] == "train" else _cli(*args)
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and message in out.stderr


@pytest.mark.parametrize("args, message", [
    (("train", "--task", "door", "--ucb-c", "abc"), "argument --ucb-c: invalid float value: 'abc'"),
    (("train", "--task", "door", "--action-frame", "hand"), "argument --action-frame: invalid choice: 'hand'"),
    (("frobnicate",), "invalid choice: 'frobnicate'"),
])
def test_a_malformed_command_line_is_one_line_exit_2(args, message):
    out = _cli(*args)
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and message in out.stderr and "--help" in out.stderr


def test_an_unreachable_ray_address_is_one_line_exit_2_in_seconds(tmp_path):
    """Ray itself waits for good on a closed local port; the sweep must say so and stop."""
    out = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "sweep", "--tasks", "slide", "--ablations", "cip",
                          "--seeds", "1", "--episodes", "1", "--address", "127.0.0.1:1", "--out", str(tmp_path)],
                         capture_output=True, text=True, check=False, timeout=60)
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "cannot reach the Ray cluster at 127.0.0.1:1" in out.stderr
