"""Fast Downward run as a program: the driver that ships in ``up_fast_downward``, on PDDL text we write.

Why not through unified-planning's ``OneshotPlanner``: importing UP's engine stack pulls in ConfigSpace
and scipy.stats -- over a second of ``cip-tamp plan``'s start-up, more than the search. The command line,
the two configurations, the timeout and the reading of the driver's exit code are those of
up_fast_downward 0.5's engines ``fast-downward`` (lama-first) and ``fast-downward-opt`` (A* with LM-cut,
the goal behind one more action so the search needs no axioms), so the answers are the same.
"""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path

from cip_tamp.cip.interface import CIP
from cip_tamp.pddl import Formula
from cip_tamp.scene.planning_domain import PlanningDomain
from cip_tamp.tamp.answer import EngineAnswer, Step
from cip_tamp.tamp.grounding import GroundedState
from cip_tamp.tamp.pddl_task import PddlTask, write_task

SEARCH = {"fast-downward": ("--alias", "lama-first"), "fast-downward-opt": ("--search", "astar(lmcut())")}
# https://www.fast-downward.org/ExitCodes, read as up_fast_downward reads them
_EXIT_STATUS = {**dict.fromkeys((10, 11), "UNSOLVABLE_PROVEN"), **dict.fromkeys((12, 13), "UNSOLVABLE_INCOMPLETELY"),
                34: "UNSUPPORTED_PROBLEM", **dict.fromkeys((21, 23), "TIMEOUT"),
                **dict.fromkeys((20, 22, 24), "MEMOUT")}
_GRACE_S = 5.0  # after the timeout, how long the stopped driver may take to exit before it is killed


class FastDownwardMissing(Exception):
    """The ``up_fast_downward`` package (which carries the driver and the search binary) is not installed."""


def driver() -> Path:
    """The driver script; found without importing the package (its ``__init__`` imports UP's engines)."""
    spec = importlib.util.find_spec("up_fast_downward")
    script = Path(spec.origin).parent / "downward" / "fast-downward.py" if spec and spec.origin else None
    if script is None or not script.is_file():
        raise FastDownwardMissing("the up_fast_downward package with its downward driver is not installed")
    return script


def _command(engine: str, script: Path, folder: Path) -> list[str]:
    option, config = SEARCH[engine]
    cmd = [sys.executable, str(script), "--plan-file", str(folder / "plan.txt"), "--sas-file",
           str(folder / "output.sas"), "--log-level", "info"]
    files = [str(folder / "domain.pddl"), str(folder / "problem.pddl")]
    return cmd + [option, config, *files] if option == "--alias" else cmd + files + ["--search-options", option, config]


def _run(cmd: list[str], folder: Path, timeout_s: float) -> int | None:
    """The driver's exit code, or ``None`` if it ran out of time (its whole process group is stopped)."""
    process = subprocess.Popen(cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        _stop(process, signal.SIGTERM)  # translator and search are the driver's children
        try:
            process.communicate(timeout=_GRACE_S)
        except subprocess.TimeoutExpired:
            _stop(process, signal.SIGKILL)
            process.communicate()
        return None if process.returncode != 0 else 0
    return process.returncode


def _stop(process: subprocess.Popen, sig: signal.Signals) -> None:
    try:
        os.killpg(process.pid, sig)
    except ProcessLookupError:
        pass


def _plan(task: PddlTask, plan_file: Path) -> tuple[Step, ...] | None:
    if not plan_file.is_file():
        return None
    steps = []
    for line in plan_file.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.strip().startswith(";"):
            action, *objects = line.strip().strip("()").split()
            if action != task.goal_action:
                steps.append((task.original[action], tuple(task.original[o] for o in objects)))
    return tuple(steps)


def solve(engine: str, domain: PlanningDomain, skills: Iterable[CIP], state: GroundedState, goal: Formula,
          timeout_s: float) -> EngineAnswer:
    """``engine`` (a key of :data:`SEARCH`) on the task, in a temporary folder that is always removed."""
    try:
        script = driver()
    except FastDownwardMissing as err:
        return EngineAnswer(None, f"{engine}: not available ({err})")
    task = write_task(domain, skills, state, goal, goal_action=engine == "fast-downward-opt")
    with tempfile.TemporaryDirectory(prefix="cip-tamp-fd-") as name:
        folder = Path(name)
        (folder / "domain.pddl").write_text(task.domain, encoding="utf-8")
        (folder / "problem.pddl").write_text(task.problem, encoding="utf-8")
        try:
            code = _run(_command(engine, script, folder), folder, timeout_s)
        except OSError as err:
            return EngineAnswer(None, f"{engine}: failed ({type(err).__name__}: {err})")
        steps = _plan(task, folder / "plan.txt")
    if code is None:
        return EngineAnswer(None, f"{engine}: TIMEOUT")
    if code in (0, 1, 2, 3):
        if steps is not None:
            return EngineAnswer(steps, f"{engine}: SOLVED_SATISFICING")
        status = "UNSOLVABLE_PROVEN" if engine == "fast-downward-opt" else "UNSOLVABLE_INCOMPLETELY"
    else:
        status = _EXIT_STATUS.get(code, "INTERNAL_ERROR")
    return EngineAnswer(None, f"{engine}: {status}", proven=status == "UNSOLVABLE_PROVEN")
