"""``cip-tamp sweep`` without a simulator: the options its errors name, which runs it reuses, its summary."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from cip_tamp.cli.main import main
from cip_tamp.learning.sweep import SweepArgs, aggregate, plan
from cip_tamp.schema import to_dict

SMALL = ("--tasks", "slide", "--ablations", "cip", "--seeds", "2", "--episodes", "4", "--eval-every", "2",
         "--checkpoint-every", "2")


def sweep(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["sweep", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def record(folder: Path, options: dict, episodes: list[int], checkpoint: bool = False) -> None:
    """A run folder as train leaves it: its options, the evaluations so far, maybe a checkpoint."""
    folder.mkdir(parents=True)
    (folder / "run.json").write_text(json.dumps(options))
    with open(folder / "metrics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["episode", "success_rate", "joint_limit_rate", "interventions", "wall_time"])
        w.writeheader()
        w.writerows({"episode": e, "success_rate": e / 4, "joint_limit_rate": 0.0, "interventions": 2.0,
                     "wall_time": 3.0} for e in episodes)
    if checkpoint:
        (folder / "checkpoint.pt").write_bytes(b"")


@pytest.mark.parametrize("args, message", [
    (("--episodes", "-1"), "--episodes: expected at least 1"),
    (("--seeds", "0"), "--seeds: expected at least 1"),
    (("--parallel", "0"), "--parallel: expected at least 1"),
    (("--eval-every", "2"), "--eval-every: expected a multiple of --checkpoint-every (5)"),
    (("--eval-every", "4", "--checkpoint-every", "3"), "--eval-every: expected a multiple of --checkpoint-every (3)"),
])
def test_an_out_of_range_sweep_option_is_named_as_given(capsys, tmp_path, args, message):
    code, _, err = sweep(capsys, "--tasks", "slide", "--out", str(tmp_path / "s"), *args)
    assert code == 2 and err.count("\n") == 1 and message in err
    assert not (tmp_path / "s").exists()


def test_sweep_passes_checkpoint_every_to_every_run(tmp_path):
    args = SweepArgs(tasks=("slide",), ablations=("cip",), seeds=2, episodes=4, eval_every=2, checkpoint_every=1,
                     out=str(tmp_path))
    assert [(a.eval_every, a.checkpoint_every) for a in plan(args)] == [(2, 1), (2, 1)]


def test_a_rerun_with_other_options_refuses_to_reuse_finished_or_started_runs(capsys, tmp_path):
    out = tmp_path / "s"
    code, listed, _ = sweep(capsys, *SMALL, "--out", str(out), "--dry-run")
    assert code == 0 and listed.split() == ["start", str(out / "slide-cip-0"), "start", str(out / "slide-cip-1")]
    first, second = plan(SweepArgs(tasks=("slide",), ablations=("cip",), seeds=2, episodes=4, eval_every=2,
                                   checkpoint_every=2, out=str(out)))
    record(Path(first.out), to_dict(first), [2, 4])  # finished
    record(Path(second.out), to_dict(second), [2], checkpoint=True)  # killed after its first evaluation
    code, listed, _ = sweep(capsys, *SMALL, "--out", str(out), "--dry-run")
    assert code == 0 and listed.split() == ["resume", second.out]  # the same options: reuse and resume
    for dry in ((), ("--dry-run",)):  # refused before Ray starts, with or without --dry-run
        code, listed, err = sweep(capsys, *SMALL, "--out", str(out), "--td3-n-step", "3", "--action-frame", "world",
                                  *dry)
        assert code == 2 and listed == "" and err.count("\n") == 1
        assert f"{first.out}: this run was started with --action-frame tcp (given world), --td3-n-step 10 " \
               "(given 3); rerun the sweep with the options" in err
    (Path(first.out) / "run.json").unlink()  # a folder without its options: only the started run is checked
    code, _, err = sweep(capsys, *SMALL, "--out", str(out), "--td3-n-step", "3", "--dry-run")
    assert code == 2 and f"{second.out}: this run was started with --td3-n-step 10 (given 3)" in err


def test_the_summary_holds_numbers(tmp_path):
    args = SweepArgs(tasks=("slide",), ablations=("cip",), seeds=2, episodes=4, eval_every=2, checkpoint_every=2,
                     out=str(tmp_path))
    for run, rate in zip(plan(args), (0.5, 1.0)):
        record(Path(run.out), to_dict(run), [2, 4])
        lines = (Path(run.out) / "metrics.csv").read_text().replace("1.0,0.0", f"{rate},0.0")
        (Path(run.out) / "metrics.csv").write_text(lines)
    with open(aggregate(args)) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1
    row = {k: v if k in ("task", "ablation") else float(v) for k, v in rows[0].items()}
    assert row == {"task": "slide", "ablation": "cip", "seeds": 2, "episodes": 4,
                   "eval_success_mean": 0.75, "eval_success_se": 0.25,
                   "joint_limit_rate_mean": 0.0, "joint_limit_rate_se": 0.0,
                   "interventions_mean": 2.0, "interventions_se": 0.0, "wall_time_s_mean": 3.0, "wall_time_s_se": 0.0}


@pytest.mark.slow
def test_a_run_that_refuses_to_start_stops_the_sweep_in_one_line(tmp_path):
    """The refusal happens in a Ray worker (here: a started run whose checkpoint is damaged); the sweep
    must say it as train would, not as a remote traceback."""
    out = tmp_path / "s"
    run, = plan(SweepArgs(tasks=("slide",), ablations=("cip",), seeds=1, episodes=4, eval_every=2,
                          checkpoint_every=2, out=str(out)))
    record(Path(run.out), to_dict(run), [2])
    (Path(run.out) / "checkpoint.pt").write_bytes(b"not a checkpoint")
    done = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", "sweep", *SMALL, "--seeds", "1", "--out", str(out)],
                          capture_output=True, text=True, check=False, timeout=300)
    assert done.returncode == 2
    last = done.stderr.replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith(f"cip-tamp sweep: error: {run.out}/checkpoint.pt: unreadable checkpoint"), done.stderr
    assert "Traceback" not in done.stderr


def test_a_sweep_runs_every_task_and_ablation_of_a_seed_before_the_next_seed(tmp_path):
    """So a sweep stopped part-way can already be compared across tasks and ablations."""
    args = SweepArgs(tasks=("door", "slide"), ablations=("cip", "head"), seeds=2, episodes=4, eval_every=2,
                     eval_episodes=1, checkpoint_every=1, out=str(tmp_path))
    assert [(a.seed, a.task, a.ablation) for a in plan(args)] == [
        (0, "door", "cip"), (0, "door", "head"), (0, "slide", "cip"), (0, "slide", "head"),
        (1, "door", "cip"), (1, "door", "head"), (1, "slide", "cip"), (1, "slide", "head")]
