"""``evaluate`` over scenes: its progress bar on Ray (scenes that fail at once, so no simulation runs)."""

from __future__ import annotations

import pytest

from cip_tamp.tamp import evaluation, parse_goal
from cip_tamp.tamp.session import RunRequest


@pytest.mark.slow
def test_evaluate_on_ray_moves_its_progress_bar_as_each_scene_arrives(capsys):
    ray = pytest.importorskip("ray")
    request = RunRequest("no_such_domain", "(open drawer1)", parse_goal("(open drawer1)"))
    try:
        result = evaluation.evaluate_goal(request, 2, use_ray=True)
    finally:
        ray.shutdown()
    assert [r["seed"] for r in result["per_scene"]] == [0, 1]
    assert all(r["reason"].startswith("error: unknown domain 'no_such_domain'") for r in result["per_scene"])
    bar = capsys.readouterr().err
    assert "scenes:" in bar and "1/2" in bar and "2/2" in bar  # one update per scene, not one at the end
