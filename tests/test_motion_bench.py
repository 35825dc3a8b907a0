"""The motion benchmark's quick run: every figure present, the queries solved (timings not asserted)."""

from __future__ import annotations

import pytest

from cip_tamp.cli.bench import load


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # pybullet-planning imports scipy.spatial.kdtree
def test_motion_benchmark_quick_run():
    figures = load("motion").run(quick=True)
    for key in ("queries", "success_rate", "median_ms", "p95_ms", "collision_checks_per_s",
                "pybullet_planning_median_ms", "pybullet_planning_ratio"):
        assert key in figures
    assert figures["queries"] == 14 and figures["success_rate"] >= 0.9, figures
    assert figures["collision_checks_per_s"] > figures["fcl_single_checks_per_s"]
    if figures["pybullet_planning_median_ms"] is None:
        assert figures["pybullet_planning_reason"]
