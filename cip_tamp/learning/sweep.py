"""Sweeps over tasks × ablations × seeds on Ray (local by default, ``address`` for a cluster).

Why resumable by folder: every run lives in ``<out>/<task>-<ablation>-<seed>``; a finished run (its
``metrics.csv`` reached the episode budget) is skipped, a started one resumes from its checkpoint, so
re-running the same command after an interruption only does what is left -- and only the same command:
a run on disk that was started with other options (its ``run.json``) is refused, as ``train --resume``
refuses it. Results are aggregated into ``summary.csv`` (mean and standard error over seeds, numeric
columns) and the Fig.-3 plot.
"""

from __future__ import annotations

import csv
import dataclasses
import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from cip_tamp.action_config import ActionFrame
from cip_tamp.atomic import write_bytes
from cip_tamp.errors import CipTampError
from cip_tamp.learning.checkpoint import CHECKPOINT
from cip_tamp.learning.plot import load_curves, plot_curves
from cip_tamp.learning.run_record import RUN_JSON, refuse_other_options
from cip_tamp.learning.tasks import ABLATIONS, ablation, task
from cip_tamp.learning.td3 import TD3Config
from cip_tamp.learning.train_args import TrainArgs
from cip_tamp.learning.trainer import METRICS, train
from cip_tamp.ray_cluster import start_ray
from cip_tamp.schema import require, to_dict


@dataclass(frozen=True)
class SweepArgs:
    """One sweep (the fields are the ``cip-tamp sweep`` options)."""

    tasks: tuple[str, ...] = ("door", "drawer", "slide", "lever")  # task names
    ablations: tuple[str, ...] = tuple(ABLATIONS)  # ablation names
    seeds: int = 3  # seeds 0..n-1 per task × ablation
    episodes: int = 50  # training episodes per run
    eval_every: int = 10  # episodes between evaluations
    eval_episodes: int = 10  # deterministic evaluation episodes per evaluation
    checkpoint_every: int = TrainArgs.checkpoint_every  # episodes between checkpoints (--eval-every a multiple of it)
    out: str = "runs/sweep"  # one folder per run, plus summary.csv and curves.png
    address: str = ""  # Ray cluster address ('auto', 'ray://host:10001'); empty: a local Ray
    parallel: int = 1  # runs at once on a local Ray (this machine: 1, its 2 cores are shared)
    action_frame: ActionFrame = TrainArgs.action_frame  # axes every run's actions are read in (grip, tcp, world)
    grasp_start_shaping: bool = TrainArgs.grasp_start_shaping  # reward shaping Φ from a grasp start too
    td3: TD3Config = field(default_factory=TD3Config)  # the same TD3 options for every run (--td3-...)

    def __post_init__(self) -> None:
        for t in self.tasks:
            task(t)
        for a in self.ablations:
            ablation(a)
        for name in ("seeds", "parallel"):
            require(getattr(self, name) >= 1, name, "expected at least 1")
        self.run_args(self.tasks[0], self.ablations[0], 0)  # train's checks of the options it passes on

    def run_args(self, task_name: str, ablation_name: str, seed: int) -> TrainArgs:
        """The ``train`` options of one run: the sweep's own, train's defaults for the rest; the fields
        have the same names, so an error names the sweep option that was given."""
        return TrainArgs(task=task_name, ablation=ablation_name, episodes=self.episodes, seed=seed,
                         out=str(run_folder(self, task_name, ablation_name, seed)), eval_every=self.eval_every,
                         eval_episodes=self.eval_episodes, checkpoint_every=self.checkpoint_every, progress=False,
                         action_frame=self.action_frame, grasp_start_shaping=self.grasp_start_shaping, td3=self.td3)


def run_folder(args: SweepArgs, task_name: str, ablation_name: str, seed: int) -> Path:
    return Path(args.out) / f"{task_name}-{ablation_name}-{seed}"


def finished(folder: Path, episodes: int) -> bool:
    if not (folder / METRICS).exists():
        return False
    with open(folder / METRICS) as f:
        rows = list(csv.DictReader(f))
    return bool(rows) and int(rows[-1]["episode"]) >= episodes


def plan(args: SweepArgs) -> list[TrainArgs]:
    """The runs still to do, resuming the started ones; the finished ones are left out. A run on disk
    is reused only if it was started with these options (refused before anything runs otherwise).

    Seed-major order: a sweep stopped part-way has every task × ablation with its first seeds, which
    can already be plotted and compared, rather than all seeds of the first tasks and nothing else."""
    todo = []
    for seed in range(args.seeds):
        for t in args.tasks:
            for a in args.ablations:
                run = args.run_args(t, a, seed)
                folder, done = Path(run.out), finished(Path(run.out), args.episodes)
                started = (folder / CHECKPOINT).exists()
                if done or started:
                    refuse_other_options(folder, to_dict(run), "rerun the sweep with the options it was started "
                                         f"with ({folder / RUN_JSON}), or give another --out")
                if not done:
                    todo.append(dataclasses.replace(run, resume=started))
    return todo


def _train_remote(args: TrainArgs) -> str:
    train(args)
    return args.out


def _result(ref: Any) -> str:
    """A run's folder; a run that refused (a :class:`CipTampError` in its worker) stops the sweep with
    that error's one line, not with Ray's remote traceback around it."""
    import ray

    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as err:
        if isinstance(err.cause, CipTampError):
            raise err.cause from None
        raise


def run_sweep(args: SweepArgs) -> Path:
    """Run what is left on Ray, then write ``summary.csv`` and ``curves.png``; returns the summary path."""
    import ray  # imported here: only the sweep needs Ray, and importing it takes seconds

    todo = plan(args)
    if todo:
        if args.address:
            start_ray(args.address)
        else:
            start_ray(num_cpus=args.parallel)
        try:
            remote = ray.remote(num_cpus=1)(_train_remote)
            pending = [remote.remote(a) for a in todo]
            with tqdm(total=len(todo), desc="sweep", unit="run") as bar:
                while pending:  # a timeout, so Ctrl-C is seen between runs' completions
                    done, pending = ray.wait(pending, num_returns=1, timeout=1.0)
                    for ref in done:
                        bar.set_postfix(last=Path(_result(ref)).name)
                        bar.update(1)
        finally:
            ray.shutdown()
    return aggregate(args)


# summary.csv column prefix → metrics.csv column; each becomes <prefix>_mean and <prefix>_se
SUMMARY_STATS = {"eval_success": "success_rate", "joint_limit_rate": "joint_limit_rate",
                 "interventions": "interventions", "wall_time_s": "wall_time"}


def _mean_se(values: list[float]) -> tuple[float, float]:
    """Mean and standard error over seeds (0 for one seed); plain numbers, so the CSV is data."""
    v = np.array(values, dtype=float)
    se = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0
    return round(float(v.mean()), 6), round(float(se), 6)


def aggregate(args: SweepArgs) -> Path:
    """``summary.csv``: per task and ablation, mean and standard error over seeds at each run's last
    evaluation, as numeric columns (``eval_success_mean``, ``eval_success_se``, ...); and ``curves.png``."""
    curves = load_curves([Path(args.out)])
    rows = []
    for (t, a), seeds in sorted(curves.items()):
        last = [s[max(s)] for s in seeds]
        row = {"task": t, "ablation": a, "seeds": len(seeds), "episodes": int(max(seeds[0]))}
        for prefix, column in SUMMARY_STATS.items():
            row[f"{prefix}_mean"], row[f"{prefix}_se"] = _mean_se([r[column] for r in last])
        rows.append(row)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    out = Path(args.out) / "summary.csv"
    write_bytes(out, buf.getvalue().encode())
    plot_curves(curves, Path(args.out) / "curves.png")
    return out


__all__ = ["SweepArgs", "aggregate", "finished", "plan", "run_folder", "run_sweep"]
