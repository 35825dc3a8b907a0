"""The ablation tables of ``docs/fig3.md``: per task, one row per ablation, read off the same curves the
figure draws, so the table and the figure cannot disagree.

Why the mean curve for "episodes to": the paper reads its thresholds off the mean over seeds; how many
seeds reached the threshold at any evaluation is given beside it, since a mean can cross 50 % with one seed
at 100 % and one at 0 %.
"""

from __future__ import annotations

import numpy as np

from cip_tamp.learning.plot import Curves, summary
from cip_tamp.learning.tasks import ABLATIONS, TASKS

THRESHOLDS = (0.5, 0.8)
HEADER = ("ablation", "seeds", "episodes", "to 50 %", "to 80 %", "final success", "best to date",
          "joint-limit rate", "seeds ≥ 80 %")


def first_reaching(episodes: np.ndarray, values: np.ndarray, threshold: float) -> int | None:
    """The first evaluation episode at which ``values`` reach ``threshold`` (None: never)."""
    hit = np.flatnonzero(values >= threshold - 1e-9)
    return int(episodes[hit[0]]) if hit.size else None


def _pm(mean: float, se: float) -> str:
    return f"{mean:.2f} ± {se:.2f}"


def task_rows(curves: Curves, task: str) -> list[tuple[str, ...]]:
    """One row per ablation of ``task`` that has runs, in the paper's order."""
    raw, best = summary(curves, "success_rate"), summary(curves, "success_rate", best=True)
    violations = summary(curves, "joint_limit_rate")
    rows = []
    for a in ABLATIONS:
        if (task, a) not in raw:
            continue
        x, mean, se = raw[(task, a)]
        reached = [first_reaching(np.array(sorted(s)), np.array([s[e]["success_rate"] for e in sorted(s)]), 0.8)
                   for s in curves[(task, a)]]
        to = [first_reaching(x, mean, t) for t in THRESHOLDS]
        rows.append((a, str(len(curves[(task, a)])), str(int(x[-1])), *("—" if e is None else str(e) for e in to),
                     _pm(mean[-1], se[-1]), _pm(best[(task, a)][1][-1], best[(task, a)][2][-1]),
                     _pm(violations[(task, a)][1][-1], violations[(task, a)][2][-1]),
                     f"{sum(r is not None for r in reached)} of {len(reached)}"))
    return rows


COST_HEADER = ("task", "ablation", "runs", "wall s (mean)", "env steps (mean)", "env steps / s")


def cost_rows(curves: Curves) -> list[tuple[str, ...]]:
    """Per task × ablation, what a run cost at its last evaluation: wall time, env steps, and their ratio
    (each training step carries a TD3 update; the evaluations between run in the same wall time)."""
    rows = []
    for t in TASKS:
        for a in ABLATIONS:
            if (t, a) not in curves:
                continue
            last = [s[max(s)] for s in curves[(t, a)]]
            wall, steps = np.mean([r["wall_time"] for r in last]), np.mean([r["env_steps"] for r in last])
            rows.append((t, a, str(len(last)), f"{wall:.0f}", f"{steps:.0f}", f"{steps / wall:.1f}"))
    return rows


def _table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header), *("| " + " | ".join(r) + " |" for r in rows)]


def markdown_tables(curves: Curves) -> str:
    """A Markdown table per task (mean ± standard error over seeds at the last evaluation every seed reached),
    then one of what the runs cost."""
    out = []
    for t in TASKS:
        rows = task_rows(curves, t)
        if not rows:
            continue
        out += [f"### {t}", "", *_table(HEADER, rows), ""]
    out += ["### cost per run", "", *_table(COST_HEADER, cost_rows(curves)), ""]
    return "\n".join(out)
