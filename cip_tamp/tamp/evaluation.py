"""Evaluating a goal over many randomised scenes, with no further learning: success rate and why not.

Scenes ``seed, seed+1, ...`` are sampled from the domain's declared ranges; each is one
:func:`~cip_tamp.tamp.session.execute_goal`. Sequential by default (with a progress bar); on Ray when
asked (local, or a cluster at ``address``). A scene that cannot be planned counts as a failure with
its one-line error as the reason -- an evaluation never stops half-way on one bad scene.
"""

from __future__ import annotations

import dataclasses
import statistics
from collections import Counter
from typing import Any

from tqdm import tqdm

from cip_tamp.errors import CipTampError
from cip_tamp.ray_cluster import start_ray
from cip_tamp.tamp.report import run_failure
from cip_tamp.tamp.session import RunRequest, execute_goal


def run_scene(request: RunRequest) -> dict[str, Any]:
    """One scene's row: success, the failure reason, how many unexpected contacts, wall time."""
    try:
        report = execute_goal(request)
    except CipTampError as err:
        return {"seed": request.seed, "success": False, "reason": f"error: {err}", "contacts": 0, "wall_s": 0.0}
    return {"seed": request.seed, "success": report.success, "reason": run_failure(report),
            "contacts": len(report.unexpected_contacts), "wall_s": report.wall_time_s}


def _locally(requests: list[RunRequest], bar: tqdm) -> list[dict[str, Any]]:
    rows = []
    for request in requests:
        rows.append(run_scene(request))
        bar.update()
    return rows


def _on_ray(requests: list[RunRequest], address: str | None, bar: tqdm) -> list[dict[str, Any]]:
    """The scenes on Ray, ``bar`` moved on as each scene's result arrives (not all at the end)."""
    import ray

    start_ray(address, ignore_reinit_error=True)
    remote = ray.remote(run_scene)
    pending = [remote.remote(r) for r in requests]
    index = {ref: k for k, ref in enumerate(pending)}
    rows: list[dict[str, Any]] = [{} for _ in requests]
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for ref in done:
            rows[index[ref]] = ray.get(ref)
            bar.update()
    return rows


def evaluate_goal(request: RunRequest, scenes: int, ray_address: str | None = None, use_ray: bool = False,
             progress: bool = True) -> dict[str, Any]:
    """Run ``request`` on ``scenes`` consecutive scene seeds; returns the summary figures."""
    requests = [dataclasses.replace(request, seed=request.seed + k, out=None, record=False, gui=False)
                for k in range(scenes)]
    # mininterval 0: a scene takes seconds, and each finished one is worth showing
    with tqdm(total=scenes, desc="scenes", unit="scene", mininterval=0, disable=not progress) as bar:
        rows = _on_ray(requests, ray_address, bar) if use_ray else _locally(requests, bar)
    return {"domain": request.domain, "goal": request.goals_text, "first_seed": request.seed, **summary(rows)}


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The figures of :func:`run_scene` rows: success rate, failure reasons (most frequent first), runs with
    unexpected contacts, median wall time, and the rows themselves."""
    return {
        "scenes": len(rows),
        "success_rate": sum(r["success"] for r in rows) / len(rows),
        "failures": dict(Counter(r["reason"] for r in rows if not r["success"]).most_common()),
        "runs_with_unexpected_contacts": sum(r["contacts"] > 0 for r in rows),
        "median_wall_s": statistics.median(r["wall_s"] for r in rows),
        "per_scene": rows,
    }
