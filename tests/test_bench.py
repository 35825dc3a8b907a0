"""Benchmarks as a user runs them: why a comparison figure is null, and ``bench cli``'s start-up timings."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from cip_tamp.cli.bench import load as load_benchmark

ROOT = Path(__file__).resolve().parents[1]
# Requires-Dist of robosuite-1.5.2-py3-none-any.whl (its METADATA), which benchmarks/README.md installs --no-deps.
ROBOSUITE_1_5_2_REQUIRES = ("numpy>=1.13.3", "numba>=0.49.1", "scipy>=1.2.3", "mujoco>=3.3.0", "mink==0.0.5",
                            "qpsolvers[quadprog]>=4.3.1", "Pillow", "opencv-python", "pynput", "termcolor", "pytest",
                            "tqdm")


def _name(requirement: str) -> str:
    return re.split(r"[\[<>=!~; ]", requirement, maxsplit=1)[0].lower()


def test_the_bench_extra_installs_what_robosuite_needs_but_its_mink_pin():
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    installed = {_name(r) for r in project["dependencies"] + project["optional-dependencies"]["bench"]}
    needed = {_name(r) for r in ROBOSUITE_1_5_2_REQUIRES} - {"mink"}
    assert needed - installed == set()
    assert "mink" not in installed


@pytest.fixture
def robosuite_missing_numba(tmp_path, monkeypatch):
    """A robosuite that is installed but whose dependency numba is not (the --no-deps install's state)."""
    (tmp_path / "robosuite").mkdir()
    (tmp_path / "robosuite" / "__init__.py").write_text("import numba\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "robosuite", raising=False)
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails, whether or not it is installed


def test_robosuite_reason_names_the_dependency_that_failed(robosuite_missing_numba):
    rate, reason = load_benchmark("control")._robosuite_rate(1, 1)
    assert rate is None
    assert reason.startswith("robosuite not importable: No module named 'numba'"), reason
    assert "not installed" not in reason and "benchmarks/README.md" in reason


def test_robosuite_reason_without_robosuite_says_it_is_not_installed(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "robosuite", None)
    _, reason = load_benchmark("control")._robosuite_rate(1, 1)
    assert reason.startswith("robosuite not installed"), reason


@pytest.mark.slow
def test_cli_benchmark_times_plan_and_help_as_processes():
    figures = load_benchmark("cli").run(quick=True)
    assert figures["repeats"] == 1
    assert figures["plan_median_s"] > figures["plan_planning_s"] > 0  # the whole process, planning inside it
    assert figures["help_median_s"] > 0 and figures["help_cpu_median_s"] > 0 and figures["plan_cpu_median_s"] > 0


def test_cli_benchmark_is_listed_and_in_the_bench_loop():
    from cip_tamp.cli.bench import available

    assert "cli" in available()
    bench_line = next(line for line in (ROOT / "Makefile").read_text().splitlines() if "cip-tamp bench" in line)
    assert " cli;" in bench_line or " cli " in bench_line
