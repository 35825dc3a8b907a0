"""Curves and sweep bookkeeping from run folders (no simulator): mean ± s.e. over seeds, resumable plans."""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np
import pytest

from cip_tamp.cli.main import main
from cip_tamp.cli.sweep import add_arguments
from cip_tamp.errors import CipTampError
from cip_tamp.learning.cli_args import dataclass_from_args
from cip_tamp.learning.plot import load_curves, summary
from cip_tamp.learning.sweep import SweepArgs, aggregate, plan, run_folder
from cip_tamp.learning.trainer import TrainArgs
from cip_tamp.schema import to_dict


def fake_run(folder: Path, task: str, ablation: str, seed: int, success: list[float]) -> None:
    folder.mkdir(parents=True)
    (folder / "run.json").write_text(json.dumps({"task": task, "ablation": ablation, "seed": seed}))
    with open(folder / "metrics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["episode", "env_steps", "success_rate", "joint_limit_rate", "interventions",
                                           "wall_time"])
        w.writeheader()
        for i, s in enumerate(success):
            w.writerow({"episode": 10 * (i + 1), "env_steps": 100 * (i + 1), "success_rate": s, "joint_limit_rate": 0.0,
                        "interventions": 1.0, "wall_time": 2.0 * (i + 1)})


def test_summary_is_mean_and_standard_error_over_seeds(tmp_path):
    fake_run(tmp_path / "a0", "door", "cip", 0, [0.2, 0.6])
    fake_run(tmp_path / "a1", "door", "cip", 1, [0.4, 1.0])
    x, mean, se = summary(load_curves([tmp_path]), "success_rate")[("door", "cip")]
    assert x.tolist() == [10, 20] and mean == pytest.approx([0.3, 0.8])
    assert se == pytest.approx([np.std([0.2, 0.4], ddof=1) / np.sqrt(2), np.std([0.6, 1.0], ddof=1) / np.sqrt(2)])


def test_plot_command_writes_an_image(tmp_path):
    fake_run(tmp_path / "r" / "door-cip-0", "door", "cip", 0, [0.5, 1.0])
    fake_run(tmp_path / "r" / "door-e2e-0", "door", "e2e", 0, [0.0, 0.1])
    assert main(["plot", str(tmp_path / "r"), "--out", str(tmp_path / "c.png")]) == 0
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_no_runs_is_a_one_line_error(tmp_path):
    with pytest.raises(CipTampError, match="no runs"):
        load_curves([tmp_path])


def test_sweep_skips_finished_runs_and_resumes_started_ones(tmp_path):
    args = SweepArgs(tasks=("door",), ablations=("cip", "e2e"), seeds=2, episodes=20, out=str(tmp_path))
    fake_run(run_folder(args, "door", "cip", 0), "door", "cip", 0, [0.5, 0.9])  # reached 20: finished
    started = run_folder(args, "door", "e2e", 1)
    fake_run(started, "door", "e2e", 1, [0.0])
    (started / "checkpoint.pt").write_bytes(b"")
    for folder, run in ((run_folder(args, "door", "cip", 0), ("door", "cip", 0)), (started, ("door", "e2e", 1))):
        (folder / "run.json").write_text(json.dumps(to_dict(args.run_args(*run))))  # reused: the same options
    todo = {Path(a.out).name: a.resume for a in plan(args)}
    assert todo == {"door-cip-1": False, "door-e2e-0": False, "door-e2e-1": True}
    text = aggregate(args).read_text()
    assert "door,cip,1,20,0.9,0.0," in text and (tmp_path / "curves.png").exists()


def test_sweep_passes_its_td3_options_action_frame_and_shaping_to_every_run(tmp_path):
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = dataclass_from_args(SweepArgs, parser.parse_args(["--tasks", "door", "--ablations", "cip", "--seeds", "2",
                                                            "--td3-n-step", "3", "--td3-short-step", "2",
                                                            "--action-frame", "world",
                                                            "--grasp-start-shaping", "--out", str(tmp_path)]))
    runs = [(a.seed, a.td3.n_step, a.td3.short_step, a.action_frame, a.reward.grasp_start_shaping) for a in plan(args)]
    assert runs == [(0, 3, 2, "world", True), (1, 3, 2, "world", True)]
    assert SweepArgs().action_frame == TrainArgs().action_frame == "tcp"
    assert SweepArgs().grasp_start_shaping is TrainArgs().grasp_start_shaping is False


def test_best_to_date_is_the_running_maximum_of_each_seed_before_the_mean(tmp_path):
    fake_run(tmp_path / "a0", "door", "cip", 0, [0.6, 0.2, 0.4])
    fake_run(tmp_path / "a1", "door", "cip", 1, [0.0, 1.0, 0.0])
    _, mean, _ = summary(load_curves([tmp_path]), "success_rate", best=True)[("door", "cip")]
    assert mean == pytest.approx([0.3, 0.8, 0.8])


def test_the_table_reads_thresholds_off_the_mean_curve_and_counts_seeds(tmp_path, capsys):
    fake_run(tmp_path / "r" / "door-cip-0", "door", "cip", 0, [0.4, 1.0, 0.8])
    fake_run(tmp_path / "r" / "door-cip-1", "door", "cip", 1, [0.6, 0.4, 0.6])
    fake_run(tmp_path / "r" / "door-e2e-0", "door", "e2e", 0, [0.0, 0.1, 0.0])
    assert main(["plot", str(tmp_path / "r"), "--out", str(tmp_path / "c.png"), "--best-to-date", "--table"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "| cip | 2 | 30 | 10 | — | 0.70 ± 0.10 | 0.80 ± 0.20 | 0.00 ± 0.00 | 1 of 2 |" in lines
    assert "| e2e | 1 | 30 | — | — | 0.00 ± 0.00 | 0.10 ± 0.00 | 0.00 ± 0.00 | 0 of 1 |" in lines
    assert "| door | cip | 2 | 6 | 300 | 50.0 |" in lines  # what a run cost: wall, env steps, their ratio
    assert (tmp_path / "c.png").stat().st_size > 1000
