"""Running ``cip-tamp`` in the test process (seconds cheaper than a fresh interpreter per case) and the
one check every refusal must pass: exit code 2, one line on stderr, nothing else -- no work started."""

from __future__ import annotations

import shutil
from pathlib import Path

from cip_tamp.cli.main import main
from cip_tamp.paths import data_root


def run_cli(capsys, *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of ``cip-tamp ARGV``; argparse's own exits count as exit codes."""
    try:
        code = main(list(argv))
    except SystemExit as exit_:
        code = exit_.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_refused(capsys, *argv: str, fragments: tuple[str, ...] = ()) -> str:
    """Exit 2 with one line on stderr, no traceback, and no output of work (a plan, a progress bar, the
    executor's lines): the refusal came first. Returns the line."""
    code, out, err = run_cli(capsys, *argv)
    assert code == 2, err
    assert err.count("\n") == 1 and "%|" not in err and out == "", err + out
    for fragment in fragments:
        assert fragment in err, err
    return err


def own_data_folder(tmp_path: Path, monkeypatch) -> Path:
    """A data folder of the test's own (``CIP_TAMP_DATA``) to break files in: a copy of the domains, the
    shipped skills and planner profiles linked."""
    root = tmp_path / "data"
    shutil.copytree(data_root() / "domains", root / "domains")
    for kind in ("skills", "planner"):
        (root / kind).symlink_to(data_root() / kind)
    monkeypatch.setenv("CIP_TAMP_DATA", str(root))
    return root
