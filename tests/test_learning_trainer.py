"""The trainer: a smoke run writes metrics and a loadable skill; a killed run resumes to the same numbers."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from cip_tamp.cip import load_skill
from cip_tamp.cip.mlp_policy import bind_policy
from cip_tamp.learning import OBSERVATION_NAMES, TD3Config, TrainArgs, Trainer, train
from cip_tamp.learning.checkpoint import CHECKPOINT, CheckpointError, load_checkpoint
from cip_tamp.learning.run_lock import RunFolderLock
from cip_tamp.learning.run_record import refuse_other_options
from cip_tamp.schema import to_dict

torch.set_num_threads(1)


def small(out: Path, **kw) -> TrainArgs:
    base = {"task": "slide", "ablation": "safety", "episodes": 4, "out": str(out), "eval_every": 2,
            "checkpoint_every": 2, "eval_episodes": 1, "eval_start": "teleport", "learning_starts": 15,
            "batch_size": 16, "progress": False, "td3": TD3Config(hidden=(32, 32))}
    return TrainArgs(**{**base, **kw})


def rows(path: Path, drop: tuple[str, ...] = ("wall_time",)) -> list[dict]:
    with open(path) as f:
        return [{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(f)]


def test_smoke_run_with_demonstrations_writes_metrics_and_a_skill(tmp_path):
    out = tmp_path / "run"
    state = train(small(out, ablation="cip_bc", episodes=2, pretrain_updates=20, bc_warmup_steps=10, ucb_c=2.0))
    assert state.demos >= 1 and state.episode == 2
    metrics = rows(out / "metrics.csv", drop=())
    assert [int(r["episode"]) for r in metrics] == [2]
    assert {"success_rate", "joint_limit_rate", "interventions", "wall_time", "env_steps"} <= set(metrics[0])
    assert len(rows(out / "episodes.csv")) == 2
    assert json.loads((out / "run.json").read_text())["ablation"] == "cip_bc"
    skill = bind_policy(load_skill(out / "skill"))
    assert skill.spec.name == "push_slide" and skill.initiation_data["outcomes"]
    assert skill.initiation_data["c"] == 2.0  # the bandit's exploration weight travels with the skill
    action = skill.policy(np.zeros(len(OBSERVATION_NAMES), np.float32))
    assert action.shape == (13,) and np.all(np.abs(action) <= 1.0)
    best = load_skill(out / "best_skill")  # one evaluation: the best so far is the last
    assert best.spec.components["training"] == skill.spec.components["training"]
    assert skill.spec.components["training"]["n_step"] == TD3Config().n_step  # how to train it again
    reading = skill.spec.action.config  # the executor reads π's actions as it learned to write them
    assert reading.frame == "tcp" and reading.min_stiffness == 10.0


def test_a_trained_skill_acts_with_the_averaged_actor_unless_told_otherwise(tmp_path):
    saved = {}
    for choice, network in (("averaged", "actor_target"), ("online", "actor")):
        trainer = Trainer(small(tmp_path / choice, episodes=2, td3=TD3Config(hidden=(32, 32), deployed_actor=choice)))
        trainer.train()
        skill = load_skill(tmp_path / choice / "skill")
        expected = getattr(trainer.agent, network).state_dict()
        assert all(torch.equal(skill.weights[k], expected[k]) for k in expected)
        assert skill.spec.components["training"]["deployed_actor"] == choice
        obs = np.zeros(len(OBSERVATION_NAMES), np.float32)
        assert np.array_equal(trainer.agent.act(obs, deployed=True), bind_policy(skill).policy(obs))
        saved[choice] = skill.weights
    # the same run (same seed) either way, so the two skills differ only by which actor was saved
    assert any(not torch.equal(saved["averaged"][k], saved["online"][k]) for k in saved["online"])


def test_resume_without_a_checkpoint_is_a_one_line_error(tmp_path):
    with pytest.raises(CheckpointError, match="no checkpoint"):
        Trainer(small(tmp_path / "none", resume=True))


@pytest.mark.parametrize("content", [b"not a checkpoint", None])
def test_a_damaged_checkpoint_is_a_one_line_error_that_never_unpickles(tmp_path, content):
    if content is None:  # a torch file without the checkpoint's fields
        torch.save({"agent": {}}, tmp_path / CHECKPOINT)
    else:
        (tmp_path / CHECKPOINT).write_bytes(content)
    with pytest.raises(CheckpointError, match="unreadable checkpoint, damaged .* without --resume") as err:
        load_checkpoint(tmp_path)
    assert "\n" not in str(err.value) and "weights_only" not in str(err.value)


def test_a_fresh_start_refuses_to_overwrite_a_run_folder(tmp_path):
    (tmp_path / CHECKPOINT).write_bytes(b"a killed run's checkpoint")
    with pytest.raises(CheckpointError, match="already holds a run .*add --resume"):
        Trainer(TrainArgs(task="slide", ablation="cip", episodes=2, out=str(tmp_path)))
    assert (tmp_path / CHECKPOINT).read_bytes() == b"a killed run's checkpoint"


def test_resume_refuses_other_options_but_may_train_longer(tmp_path):
    out = tmp_path / "run"
    train(small(out, episodes=2))
    short = TD3Config().short_step
    with pytest.raises(CheckpointError, match="started with --ucb-c 1.0 \\(given 2.0\\), --td3-short-step "
                                              f"{short} \\(given {short + 1}\\); resume with the options") as err:
        Trainer(small(out, resume=True, ucb_c=2.0, td3=TD3Config(hidden=(32, 32), short_step=short + 1)))
    assert "\n" not in str(err.value)
    Trainer(small(out, episodes=6, resume=True))  # more episodes is what --resume is for
    started = json.loads((out / "run.json").read_text())
    del started["td3"]["short_step"]  # a run from before the option: it had none
    (out / "run.json").write_text(json.dumps(started))
    with pytest.raises(CheckpointError, match="started with --td3-short-step 0"):
        Trainer(small(out, resume=True, td3=TD3Config(hidden=(32, 32), short_step=short + 1)))
    (out / "run.json").write_text("[1, 2")
    with pytest.raises(CheckpointError, match="run.json: not readable JSON"):
        Trainer(small(out, resume=True))


def test_resume_of_a_run_older_than_an_option_compares_what_it_did_or_refuses(tmp_path):
    """A run.json from before --action-frame was trained in world axes: resuming it in the default hand's
    axes would silently turn it into another run. An option run.json lacks is compared with the value
    runs had before it; one without a known earlier value is refused, never ignored (train --resume and
    sweep both ask refuse_other_options)."""
    started = to_dict(small(tmp_path))
    del started["action_frame"]
    (tmp_path / "run.json").write_text(json.dumps(started))
    with pytest.raises(CheckpointError, match="started with --action-frame world \\(given tcp\\); resume"):
        refuse_other_options(tmp_path, to_dict(small(tmp_path, resume=True)), "resume with ...")
    refuse_other_options(tmp_path, to_dict(small(tmp_path, resume=True, action_frame="world")), "")  # as trained
    del started["batch_size"]
    (tmp_path / "run.json").write_text(json.dumps(started))
    with pytest.raises(CheckpointError, match="started with --batch-size not recorded \\(given 16\\)") as err:
        refuse_other_options(tmp_path, to_dict(small(tmp_path, action_frame="world")), "resume with ...")
    assert "\n" not in str(err.value)


def test_resume_with_other_network_options_is_a_one_line_error(tmp_path):
    out = tmp_path / "run"
    train(small(out, episodes=2, td3=TD3Config(hidden=(32, 32), critic_layer_norm=False)))
    (out / "run.json").unlink()  # the networks are the last check, for a folder without its options
    with pytest.raises(CheckpointError, match="do not fit these --td3-... options") as err:
        Trainer(small(out, episodes=4, resume=True))
    assert "\n" not in str(err.value) and "run.json" in str(err.value)


@pytest.mark.slow
def test_killed_run_resumes_to_the_same_numbers(tmp_path):
    whole = tmp_path / "whole"
    train(small(whole, episodes=4))
    killed = tmp_path / "killed"
    cmd = [sys.executable, "-m", "cip_tamp.cli.main", "train", "--task", "slide", "--ablation", "safety",
           "--episodes", "4", "--out", str(killed), "--eval-every", "2", "--checkpoint-every", "2",
           "--eval-episodes", "1", "--eval-start", "teleport", "--learning-starts", "15", "--batch-size", "16",
           "--no-progress", "--td3-hidden", "32", "32"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not (killed / CHECKPOINT).exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = len(rows(killed / "episodes.csv"))
    assert done < 4, "the run finished before it could be killed"
    state = Trainer(small(killed, episodes=4, resume=True)).train()
    assert state.episode == 4
    assert rows(killed / "episodes.csv") == rows(whole / "episodes.csv")
    assert rows(killed / "metrics.csv") == rows(whole / "metrics.csv")
    for folder in ("skill", "best_skill"):
        a, b = load_skill(whole / folder), load_skill(killed / folder)
        assert all(torch.equal(a.weights[k], b.weights[k]) for k in a.weights)
    rates = [float(r["success_rate"]) for r in rows(whole / "metrics.csv")]
    best = load_skill(whole / "best_skill").spec.components["training"]
    assert best["eval_success_rate"] == max(rates)
    assert best["episodes"] == 2 * (1 + rates.index(max(rates)))  # the first evaluation at the best rate


def test_train_args_validate_the_schedule():
    with pytest.raises(ValueError, match="multiple of --checkpoint-every"):
        dataclasses.replace(small(Path("x")), eval_every=3)


@pytest.mark.slow
def test_two_trains_into_one_folder_the_second_is_refused_and_a_kill_frees_the_folder(tmp_path):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "cip_tamp.cli.main", "train", "--task", "slide", "--ablation", "safety",
           "--episodes", "50", "--out", str(out), "--eval-episodes", "1", "--eval-start", "teleport",
           "--learning-starts", "15", "--batch-size", "16", "--no-progress", "--td3-hidden", "32", "32"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    try:
        deadline = time.time() + 120
        while all(p.poll() is None for p in procs) and time.time() < deadline:
            time.sleep(0.05)
        refused, running = sorted(procs, key=lambda p: p.poll() is None)
        assert refused.poll() == 2 and running.poll() is None, "the second train was not refused while the first ran"
        err = refused.stderr.read()
        assert err.count("\n") == 1 and f"{out}: another cip-tamp train (pid {running.pid}) holds this run folder" in err
    finally:
        for p in procs:
            p.kill()
            p.communicate()
    RunFolderLock(out).release()  # the killed run's lock went with it


@pytest.mark.slow
def test_train_says_what_it_does_before_its_progress_bar(tmp_path):
    cmd = [sys.executable, "-m", "cip_tamp.cli.main", "train", "--task", "slide", "--ablation", "cip_bc",
           "--demos", "1", "--pretrain-updates", "5", "--bc-warmup-steps", "5", "--episodes", "1", "--eval-every", "1",
           "--checkpoint-every", "1", "--eval-episodes", "1", "--eval-start", "teleport", "--batch-size", "16",
           "--td3-hidden", "32", "32", "--out", str(tmp_path / "run")]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=300)
    assert out.returncode == 0, out.stderr
    lines = out.stderr.replace("\r", "\n").splitlines()
    stages = ["train: building the slide environment", "train: recording 1 expert demonstration",
              "train: 5 pretraining updates", "train: training 1 episode"]
    at = [next((i for i, line in enumerate(lines) if line.startswith(s)), None) for s in stages]
    bar = next(i for i, line in enumerate(lines) if "slide-cip_bc-0:" in line)
    assert None not in at and at == sorted(at) and at[-1] < bar, out.stderr
