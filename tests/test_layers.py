"""The package's layering, checked on the source: every import of a ``cip_tamp`` subpackage -- also one
inside a function, which runs just as surely when that function is called -- goes to the same or a lower
layer, and the siblings ``learning`` and ``tamp`` never import each other.

Why on the source with ``ast``, not ``sys.modules`` after an import: a deferred import (the executor's
policy binding) only shows up when its function runs, and a circle is invisible once both modules load.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cip_tamp"
# Lowest first (DESIGN.md); learning and tamp share a rank: siblings that neither import the other.
RANK = {"robot": 0, "scene": 1, "world": 2, "control": 3, "perception": 4, "motion": 5, "cip": 6,
        "learning": 7, "tamp": 7, "cli": 8}
# Pairs of (importer, imported) that are forbidden although the rank allows them. The motion layer plans
# with its own model, not the simulator.
FORBIDDEN: set[tuple[str, str]] = {("motion", "world")}


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, imported module) for every absolute import in ``path``, at any depth of the tree."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
    return found


def _layer_imports() -> list[tuple[str, str, str]]:
    """(where, importing layer, imported layer) for every import between two different layers."""
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).parts
        if len(parts) < 2 or parts[0] not in RANK:
            continue  # top-level modules (errors, schema, pddl, ...) sit below every layer
        for line, module in _imports(path):
            names = module.split(".")
            if names[0] == "cip_tamp" and len(names) > 1 and names[1] in RANK and names[1] != parts[0]:
                out.append((f"{path.relative_to(PACKAGE.parent)}:{line} imports {module}", parts[0], names[1]))
    return out


def test_the_checker_sees_function_level_imports(tmp_path):
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from cip_tamp.tamp.planner import plan_task\n    import cip_tamp.learning.td3\n")
    assert [m for _, m in _imports(source)] == ["cip_tamp.tamp.planner", "cip_tamp.learning.td3"]


def test_every_import_goes_to_the_same_or_a_lower_layer():
    upward = [where for where, me, other in _layer_imports()
              if RANK[other] > RANK[me] or (me, other) in FORBIDDEN]
    assert not upward, "imports that run up the layers:\n" + "\n".join(upward)


@pytest.mark.parametrize("me, other", [("tamp", "learning"), ("learning", "tamp")])
def test_training_and_execution_are_siblings(me, other):
    crossing = [where for where, a, b in _layer_imports() if (a, b) == (me, other)]
    assert not crossing, f"{me} imports {other}:\n" + "\n".join(crossing)


@pytest.mark.parametrize("module, absent", [
    ("cip_tamp.learning", ("cip_tamp.tamp", "unified_planning")),  # every training env and Ray worker
    ("cip_tamp.tamp.executor", ("cip_tamp.learning", "torch", "gymnasium")),  # torch only once π runs
])
def test_importing_one_sibling_loads_nothing_of_the_other(module, absent):
    check = f"import sys, {module}; print(*[m for m in {absent!r} if m in sys.modules])"
    done = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, check=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join([str(PACKAGE.parent),
                                                                           os.environ.get("PYTHONPATH", "")])})
    assert done.stdout.split() == [], f"importing {module} loaded {done.stdout.split()}"
