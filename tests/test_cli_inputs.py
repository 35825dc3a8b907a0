"""Bad input is one line on stderr and exit code 2 before any work starts: option values such as seeds."""

from __future__ import annotations

import pytest
from cli_fixtures import assert_refused

KITCHEN_GOAL = ("--domain", "kitchen", "--goal", "(open drawer1)")


@pytest.mark.parametrize("args", [
    ("run", *KITCHEN_GOAL),
    ("demo",),
    ("evaluate", *KITCHEN_GOAL),
    ("grasps", "--domain", "door"),
    ("train", "--task", "slide", "--episodes", "1"),
])
def test_a_negative_seed_is_one_line_exit_2_at_once(args, tmp_path, capsys):
    out = ("--out", str(tmp_path / "o")) if args[0] != "evaluate" else ()
    assert_refused(capsys, *args, "--seed", "-1", *out, fragments=("argument --seed: expected an integer >= 0, got -1",))
    assert not (tmp_path / "o").exists()
