"""The shell blocks of ``docs/your-first-skill.md``, for the tests that run them: the doc is the one copy of
the tutorial's files and commands, so the doc and its tests cannot drift apart.

Every fenced ``bash`` block is a step a reader types; ``text`` blocks are the output it shows. A step runs in
``bash -euo pipefail`` with ``cip-tamp`` on the PATH (this interpreter's ``python -m cip_tamp.cli.main``).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

DOC = Path(__file__).parents[1] / "docs" / "your-first-skill.md"
_BLOCK = re.compile(r"^```(\w+)\n(.*?)^```$", re.DOTALL | re.MULTILINE)


def blocks(kind: str = "bash") -> list[str]:
    """The doc's fenced blocks of ``kind``, in order."""
    return [body for lang, body in _BLOCK.findall(DOC.read_text(encoding="utf-8")) if lang == kind]


def cip_tamp_on_path(folder: Path) -> dict[str, str]:
    """An environment whose ``cip-tamp`` is this interpreter's (the worktree's package, via PYTHONPATH)."""
    folder.mkdir(parents=True, exist_ok=True)
    shim = folder / "cip-tamp"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m cip_tamp.cli.main "$@"\n')
    shim.chmod(0o755)
    return {**os.environ, "PATH": f"{folder}{os.pathsep}{os.environ['PATH']}"}


def run_step(block: str, cwd: Path, env: dict[str, str], timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, check=False)


def make_domain_folder(cwd: Path) -> Path:
    """Step 1 of the tutorial (the files of the user's domain) in ``cwd``; the folder it made."""
    first = blocks()[0]
    done = run_step(first, cwd, dict(os.environ))
    assert done.returncode == 0, done.stderr
    return cwd / re.search(r"mkdir -p (\S+)", first).group(1)
