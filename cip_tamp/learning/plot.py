"""Learning curves in the style of the paper's Fig. 3: one panel per task, one line per ablation.

Top row: evaluation success rate vs training episodes; bottom row: joint-limit violation rate (fraction
of training episodes so far that ended on a joint limit). Mean ± standard error over seeds; runs are
found by their ``run.json`` under the given folders.
"""

from __future__ import annotations

import csv
import json
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cip_tamp.errors import CipTampError
from cip_tamp.learning.tasks import ABLATIONS, TASKS
from cip_tamp.learning.trainer import METRICS, RUN_JSON

Curves = dict[tuple[str, str], list[dict[int, dict[str, float]]]]  # (task, ablation) → per seed: episode → row


def find_runs(roots: list[Path]) -> list[Path]:
    return sorted({p.parent for r in roots for p in ([r / RUN_JSON] if (r / RUN_JSON).exists() else r.rglob(RUN_JSON))
                   if (p.parent / METRICS).exists()})


def load_curves(roots: list[Path]) -> Curves:
    curves: Curves = defaultdict(list)
    for run in find_runs(roots):
        args = json.loads((run / RUN_JSON).read_text())
        with open(run / METRICS) as f:
            rows = {int(r["episode"]): {k: float(v) for k, v in r.items()} for r in csv.DictReader(f)}
        curves[(args["task"], args["ablation"])].append(rows)
    if not curves:
        raise CipTampError(f"no runs (folders with {RUN_JSON} and {METRICS}) under {', '.join(map(str, roots))}")
    return curves


def best_to_date(rows: dict[int, dict[str, float]], column: str) -> dict[int, dict[str, float]]:
    """One seed's curve with ``column`` replaced by its running maximum (the paper's "best to date": the
    skill a user would keep is the best evaluated so far, not the last)."""
    best, out = -np.inf, {}
    for e in sorted(rows):
        best = max(best, rows[e][column])
        out[e] = {**rows[e], column: best}
    return out


def summary(curves: Curves, column: str, best: bool = False) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(task, ablation) → (episodes, mean, standard error) over seeds, at episodes every seed reached;
    with ``best`` each seed's curve is its best to date first."""
    out = {}
    for key, seeds in curves.items():
        if best:
            seeds = [best_to_date(s, column) for s in seeds]
        episodes = sorted(set.intersection(*(set(s) for s in seeds)))
        values = np.array([[s[e][column] for e in episodes] for s in seeds])
        se = values.std(axis=0, ddof=1) / np.sqrt(len(seeds)) if len(seeds) > 1 else np.zeros(len(episodes))
        out[key] = (np.array(episodes), values.mean(axis=0), se)
    return out


def plot_curves(curves: Curves, out: Path, best: bool = False) -> Path:
    """Success (top) and joint-limit violation rate (bottom) per task; with ``best`` the success row shows
    the best-to-date curves, each with its raw evaluation curve dashed beside it."""
    tasks = [t for t in TASKS if any(k[0] == t for k in curves)]
    fig, axes = plt.subplots(2, len(tasks), figsize=(3.6 * len(tasks), 5.6), squeeze=False, sharex="col")
    success_label = "eval success\n(best to date; raw dashed)" if best else "eval success rate"
    for row, (column, label) in enumerate((("success_rate", success_label),
                                           ("joint_limit_rate", "joint-limit\nviolation rate"))):
        stats = summary(curves, column, best=best and row == 0)
        raw = summary(curves, column) if best and row == 0 else {}
        for col, t in enumerate(tasks):
            ax = axes[row][col]
            for i, a in enumerate(ABLATIONS):
                if (t, a) not in stats:
                    continue
                x, mean, se = stats[(t, a)]
                colour = f"C{i}"
                ax.plot(x, mean, marker="o", ms=3, color=colour, label=a)
                ax.fill_between(x, mean - se, mean + se, color=colour, alpha=0.2)
                if (t, a) in raw:
                    ax.plot(raw[(t, a)][0], raw[(t, a)][1], ls="--", lw=0.8, color=colour, alpha=0.6)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            if row == 0:
                seeds = sorted({len(curves[k]) for k in curves if k[0] == t})
                ax.set_title(f"{t} (seeds: {', '.join(map(str, seeds))})")
            if row == 1:
                ax.set_xlabel("training episodes")
            if col == 0:
                ax.set_ylabel(label)
    labels = {label: handle for ax in axes[0] for handle, label in zip(*ax.get_legend_handles_labels())}
    columns = max(1, min(len(labels), 4 * len(tasks)))  # about four entries fit under one task's column
    fig.legend(list(labels.values()), list(labels), loc="lower center", ncol=columns, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.045 * -(-len(labels) // columns) + 0.01, 1, 1))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
