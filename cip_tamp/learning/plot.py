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


def summary(curves: Curves, column: str) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(task, ablation) → (episodes, mean, standard error) over seeds, at episodes every seed reached."""
    out = {}
    for key, seeds in curves.items():
        episodes = sorted(set.intersection(*(set(s) for s in seeds)))
        values = np.array([[s[e][column] for e in episodes] for s in seeds])
        se = values.std(axis=0, ddof=1) / np.sqrt(len(seeds)) if len(seeds) > 1 else np.zeros(len(episodes))
        out[key] = (np.array(episodes), values.mean(axis=0), se)
    return out


def plot_curves(curves: Curves, out: Path) -> Path:
    tasks = [t for t in TASKS if any(k[0] == t for k in curves)]
    fig, axes = plt.subplots(2, len(tasks), figsize=(3.6 * len(tasks), 5.6), squeeze=False, sharex="col")
    for row, (column, label) in enumerate((("success_rate", "eval success rate"),
                                           ("joint_limit_rate", "joint-limit violation rate"))):
        stats = summary(curves, column)
        for col, t in enumerate(tasks):
            ax = axes[row][col]
            for a in ABLATIONS:
                if (t, a) not in stats:
                    continue
                x, mean, se = stats[(t, a)]
                n = len(curves[(t, a)])
                ax.plot(x, mean, marker="o", ms=3, label=f"{a} (n={n})")
                ax.fill_between(x, mean - se, mean + se, alpha=0.2)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(t)
                ax.legend(fontsize=6, loc="lower right")
            if row == 1:
                ax.set_xlabel("training episodes")
            if col == 0:
                ax.set_ylabel(label)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
