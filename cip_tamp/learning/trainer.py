"""The training loop: demonstrations, TD3 updates, evaluation, metrics, checkpoints, exact resume.

Why the env is rebuilt after every checkpoint: a PyBullet client carries hidden state (contact caches,
body ids) across episodes, so a resumed run would start from a different simulator than the run it
continues. Rebuilding at each checkpoint boundary makes both start every stretch from a fresh client,
and with every random stream (the trainer's numpy generator, torch's RNG, per-episode env seeds) in the
checkpoint, ``--resume`` continues a killed run to the same numbers. Evaluation runs 10 deterministic
episodes on fixed scene seeds, starting by executing the head, and consumes no training randomness.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from cip_tamp.action_config import ACTION_DIM
from cip_tamp.atomic import write_bytes
from cip_tamp.cip.initiation import GraspInitiationSet
from cip_tamp.learning.checkpoint import CHECKPOINT, CheckpointError, load_checkpoint, save_checkpoint
from cip_tamp.learning.envs import CipEnv
from cip_tamp.learning.experts import ArticulationExpert
from cip_tamp.learning.grasps import NoReachableGrasp
from cip_tamp.learning.nstep import NStepWriter
from cip_tamp.learning.replay import ReplayBuffer
from cip_tamp.learning.rollout import episode_seed, evaluate_policy, run_episode
from cip_tamp.learning.run_lock import RunFolderLock
from cip_tamp.learning.run_record import RUN_JSON, refuse_other_options
from cip_tamp.learning.skill_io import save_trained_skill
from cip_tamp.learning.tasks import ablation
from cip_tamp.learning.td3 import TD3
from cip_tamp.learning.train_args import TrainArgs
from cip_tamp.schema import to_dict

METRICS = "metrics.csv"
EPISODES = "episodes.csv"
BEST_SKILL = "best_skill"  # the actor of the best evaluation so far (evaluations swing; skill/ is the last)


@dataclass
class RunState:
    """What a checkpoint restores besides networks and buffers."""

    episode: int = 0
    env_steps: int = 0
    wall_time: float = 0.0
    demos: int = 0
    initiation: dict = field(default_factory=dict)  # GraspInitiationSet.to_dict(); empty before the first env
    episodes: list[dict] = field(default_factory=list)
    metrics: list[dict] = field(default_factory=list)
    rng: dict = field(default_factory=dict)


def _count(n: int, thing: str) -> str:
    return f"{n} {thing}{'s' * (n != 1)}"


def _write_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        return
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    write_bytes(path, buf.getvalue().encode())


class Trainer:
    """One run in ``args.out``; holds the folder's lock (:mod:`run_lock`) from construction until
    :meth:`train` returns, so no other train writes the folder meanwhile."""

    def __init__(self, args: TrainArgs) -> None:
        self.args, self.out = args, Path(args.out)
        self.task, self.ablation = args.definition(), ablation(args.ablation)
        torch.set_num_threads(args.threads)
        torch.manual_seed(args.seed)
        obs_dim, act_dim = args.observation.dim, ACTION_DIM
        self.agent = TD3(obs_dim, act_dim, args.td3)
        self.buffer = ReplayBuffer(obs_dim, act_dim, args.buffer_size)
        self.demos_wanted = (self.task.demos if self.ablation.demos else 0) if args.demos < 0 else args.demos
        self.demo = ReplayBuffer(obs_dim, act_dim, max(1, 10 * self.task.horizon * self.demos_wanted))
        self.writer = self._nstep_writer(self.buffer)
        self.rng = np.random.default_rng(args.seed)
        self.state = RunState()
        self.env: CipEnv | None = None
        self.lock = RunFolderLock(self.out)  # before the folder is read: another train may be writing it
        try:
            if args.resume:
                self._restore()
            elif (self.out / CHECKPOINT).exists():  # a fresh start would overwrite that run's checkpoint
                raise CheckpointError(f"{self.out} already holds a run ({CHECKPOINT}); add --resume to continue "
                                      "it, or give another --out")
        except BaseException:
            self.lock.release()
            raise

    def _nstep_writer(self, buffer: ReplayBuffer) -> NStepWriter:
        td3 = self.args.td3
        return NStepWriter(buffer, td3.n_step, td3.gamma, td3.short_step)

    # ---- checkpoints -----------------------------------------------------------------------------
    def _checkpoint(self) -> None:
        """The CSVs first, the checkpoint last: a run killed in between resumes from the older
        checkpoint, which rewrites them, and a checkpoint on disk always has its CSVs beside it."""
        _write_csv(self.out / EPISODES, self.state.episodes)
        _write_csv(self.out / METRICS, self.state.metrics)
        self.state.rng = self.rng.bit_generator.state
        buffers = {"replay": self.buffer.state(), "demo": self.demo.state()}
        save_checkpoint(self.out, self.agent.state_dict(), buffers, dataclasses.asdict(self.state),
                        torch.get_rng_state())

    def _restore(self) -> None:
        agent, buffers, meta, torch_rng = load_checkpoint(self.out)
        refuse_other_options(self.out, to_dict(self.args), f"resume with the options it was started with "
                             f"({self.out / RUN_JSON}), or train without --resume into another --out")
        try:
            self.agent.load_state_dict(agent)
        except (RuntimeError, KeyError):  # torch's own message is a page of layer names
            raise CheckpointError(f"{self.out / CHECKPOINT}: its networks do not fit these --td3-... options; "
                                  f"resume with the options it was started with ({self.out / RUN_JSON})") from None
        self.buffer.load_state(buffers["replay"])
        self.demo.load_state(buffers["demo"])
        self.state = RunState(**meta)
        self.rng.bit_generator.state = self.state.rng
        torch.set_rng_state(torch_rng)

    def _fresh_env(self) -> CipEnv:
        if self.env is not None:
            self.state.initiation = self.env.initiation.to_dict()
            self.env.close()
        self.env = CipEnv(self.task, self.args.ablation, start_mode=self.args.train_start,
                          reward_config=self.args.reward, ucb_c=self.args.ucb_c,
                          action_frame=self.args.action_frame, observation=self.args.observation)
        if self.state.initiation:
            self.env.initiation = GraspInitiationSet.from_dict(self.state.initiation)
        return self.env

    # ---- the loop --------------------------------------------------------------------------------
    def _collect_demos(self) -> None:
        """Up to ``demos`` successful expert episodes (at most ``demo_tries`` tries): the executed (noisy)
        actions into the replay buffer, the expert's own into the demonstration buffer -- the noise shows
        the clone states off the expert's path and how the expert recovers from them (DART)."""
        env = self._fresh_env()
        expert = ArticulationExpert(env)
        tries = 0
        max_tries = self.args.demo_tries * max(1, self.demos_wanted) // 10
        self._say(f"recording {_count(self.demos_wanted, 'expert demonstration')} (at most {max_tries} tries)")
        while self.state.demos < self.demos_wanted and tries < max_tries:
            steps: list[tuple] = []
            obs, _ = env.reset(seed=episode_seed(self.args.seed, -1 - tries))
            tries += 1
            try:
                expert.reset()
            except NoReachableGrasp:  # from home, nothing the expert can reach in this scene
                continue
            while True:
                a = expert(obs)
                executed = np.clip(a + self.rng.normal(0.0, self.args.demo_noise, a.shape), -1.0, 1.0)
                next_obs, r, terminated, truncated, info = env.step(executed)
                steps.append((obs, a, executed, r, next_obs, terminated))
                obs = next_obs
                if terminated or truncated:
                    break
            if info["success"]:
                self.state.demos += 1
                demo_writer = self._nstep_writer(self.demo)
                for o, a, executed, r, o2, term in steps:
                    self.writer.add(o, executed, r, o2, term)
                    demo_writer.add(o, a, r, o2, term)
                self.writer.end_episode()
                demo_writer.end_episode()
        self.state.initiation = env.initiation.to_dict()
        if self.args.pretrain_updates and len(self.demo):
            self._say(f"{self.args.pretrain_updates} pretraining updates (critic and plain BC) on "
                      f"{_count(self.state.demos, 'demonstration')}")
        for _ in range(self.args.pretrain_updates if len(self.demo) else 0):
            self.agent.update(self.demo.sample(self.rng, self.args.batch_size),
                              self.demo.sample(self.rng, self.args.demo_batch_size), bc_only=True)

    def _act(self, obs: np.ndarray) -> np.ndarray:
        if self.state.env_steps < self._learning_starts():
            return self.rng.uniform(-1.0, 1.0, ACTION_DIM).astype(np.float32)
        a = self.agent.act(obs) + self.rng.normal(0.0, self.args.exploration_noise, ACTION_DIM)
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def _learning_starts(self) -> int:
        return 0 if len(self.demo) else self.args.learning_starts

    def _on_step(self, obs, a, r, next_obs, terminated) -> None:
        self.writer.add(obs, a, r, next_obs, terminated)
        self.state.env_steps += 1
        if self.state.env_steps < self._learning_starts():
            return
        demo = self.demo.sample(self.rng, self.args.demo_batch_size) if len(self.demo) else None
        warmup = demo is not None and self.state.env_steps < self.args.bc_warmup_steps
        for _ in range(self.args.updates_per_step):
            self.agent.update(self.buffer.sample(self.rng, self.args.batch_size), demo, bc_only=warmup)

    def _eval_row(self, t0: float) -> dict:
        results = evaluate_policy(self.agent, self.args, self.env.initiation.to_dict())
        done = self.state.episodes
        recent = done[-self.args.eval_every:]
        return {"episode": self.state.episode, "env_steps": self.state.env_steps,
                "success_rate": float(np.mean([r["success"] for r in results])),
                "eval_joint_limit_rate": float(np.mean([r["joint_limit"] for r in results])),
                "train_success_rate": float(np.mean([r["success"] for r in recent])),
                "joint_limit_rate": float(np.mean([r["joint_limit"] for r in done])),
                "interventions": float(np.mean([r["interventions"] for r in recent])),
                "wall_time": round(self.state.wall_time + time.perf_counter() - t0, 2)}

    def train(self) -> RunState:
        """Run to ``episodes``, then free the run folder (also when the run fails)."""
        try:
            return self._train()
        finally:
            self.lock.release()

    def _train(self) -> RunState:
        args = self.args
        self.out.mkdir(parents=True, exist_ok=True)
        write_bytes(self.out / RUN_JSON, json.dumps(to_dict(args), indent=1).encode())
        t0 = time.perf_counter()
        self._say(f"building the {self.task.task} environment ({args.ablation})")
        if self.state.episode == 0 and self.state.demos < self.demos_wanted and not self.state.episodes:
            self._collect_demos()
        self._fresh_env()
        self._say_training()
        bar = tqdm(total=args.episodes, initial=self.state.episode, disable=not args.progress,
                   desc=f"{self.task.task}-{args.ablation}-{args.seed}", unit="ep")
        while self.state.episode < args.episodes:
            row = run_episode(self.env, self._act, episode_seed(args.seed, self.state.episode), on_step=self._on_step)
            self.writer.end_episode()
            self.state.episode += 1
            self.state.episodes.append({"episode": self.state.episode, **row})
            bar.update(1)
            if self.state.episode % args.checkpoint_every == 0 or self.state.episode == args.episodes:
                evaluated = self.state.episode % args.eval_every == 0 or self.state.episode == args.episodes
                if evaluated:
                    self.state.metrics.append(self._eval_row(t0))
                    bar.set_postfix(eval=self.state.metrics[-1]["success_rate"])
                self._fresh_env()
                if evaluated and self._best_so_far():
                    self.save_skill(self.out / BEST_SKILL)
                self.state.wall_time += time.perf_counter() - t0
                t0 = time.perf_counter()
                self._checkpoint()
        bar.close()
        self.save_skill()
        self.env.close()
        return self.state

    def _say(self, stage: str) -> None:
        """One stderr line per stage before the progress bar, so a user sees at once what the run does."""
        if self.args.progress:
            print(f"train: {stage}", file=sys.stderr, flush=True)

    def _say_training(self) -> None:
        episode, steps, starts = self.state.episode, self.state.env_steps, self._learning_starts()
        warmup = (f"; warm-up: random actions until env step {starts}" if steps < starts else
                  f"; warm-up: plain BC until env step {self.args.bc_warmup_steps}"
                  if len(self.demo) and steps < self.args.bc_warmup_steps else "")
        self._say(f"training {_count(self.args.episodes - episode, 'episode')}"
                  f"{f' from episode {episode}' if episode else ''}{warmup}")

    def _best_so_far(self) -> bool:
        """Did the latest evaluation beat every earlier one (the first always does)?"""
        *earlier, latest = (row["success_rate"] for row in self.state.metrics)
        return all(latest > rate for rate in earlier)

    def save_skill(self, folder: Path | None = None) -> Path:
        """The current actor, UCB statistics and action reading as a skill (default ``<out>/skill``)."""
        folder = folder or self.out / "skill"
        last = self.state.metrics[-1] if self.state.metrics else {}
        training = {"ablation": self.args.ablation, "episodes": self.state.episode, "seed": self.args.seed,
                    "env_steps": self.state.env_steps, "demonstrations": self.state.demos,
                    "n_step": self.args.td3.n_step, "short_step": self.args.td3.short_step,
                    "deployed_actor": self.args.td3.deployed_actor,
                    "eval_success_rate": last.get("success_rate"), "wall_time_s": last.get("wall_time")}
        save_trained_skill(folder, self.task, self.args.ablation, self.agent.deployed, self.args.td3.hidden,
                           self.state.initiation, training, self.env.reading,
                           self.env.observation)
        return folder


def train(args: TrainArgs) -> RunState:
    return Trainer(args).train()
