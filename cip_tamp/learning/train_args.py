"""The options of one training run (``cip-tamp train``; ``sweep`` builds one per run).

Why a module of its own: the fields are the command line (``cli_args`` turns them into options and
their trailing comments into help texts) and what ``run.json`` records; the loop that runs them is
:mod:`cip_tamp.learning.trainer`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cip_tamp.action_config import TRAINING_FRAME, ActionFrame
from cip_tamp.cip.observation import ObservationReading, observation_names
from cip_tamp.cip.spec import ObservationFrame
from cip_tamp.learning.head import StartMode
from cip_tamp.learning.rewards import RewardConfig
from cip_tamp.learning.tasks import Task, ablation, resolve_task
from cip_tamp.learning.td3 import TD3Config
from cip_tamp.schema import option_name, require


@dataclass(frozen=True)
class TrainArgs:
    """One training run (the fields are the ``cip-tamp train`` options)."""

    task: str = "door"  # a shipped definition's task name: door, drawer, slide, lever, open_door, open_drawer, ...
    domain: str = ""  # with --skill: the domain (a name, or a folder you made) whose skills.yaml defines it
    skill: str = ""  # train this defined skill of --domain (instead of --task)
    definitions: str = ""  # with --skill: a skill definitions file to read instead of the domain's skills.yaml
    ablation: str = "cip_bc"  # e2e, head, safety, mv, cip, cip_bc, e2e_bc
    episodes: int = 50  # training episodes (demonstrations not counted)
    seed: int = 0
    out: str = "runs/door-cip_bc-0"  # run folder: metrics.csv, episodes.csv, checkpoint.pt, skill/, best_skill/
    resume: bool = False  # continue the run in ``out`` from its checkpoint
    eval_every: int = 10  # episodes between evaluations
    eval_episodes: int = 10
    eval_start: StartMode = "head"  # evaluation reaches the grasp by executing the head
    train_start: StartMode = "teleport"  # training teleports to the same grasp (faster)
    checkpoint_every: int = 5  # episodes between checkpoints (and env rebuilds)
    learning_starts: int = 200  # env steps of uniform random actions before learning (0 with demos)
    pretrain_updates: int = 1000  # critic + plain-BC updates on the demonstrations before the first episode
    bc_warmup_steps: int = 500  # env steps with plain BC (no RL term, no Q-filter) while the critic learns
    demo_noise: float = 0.1  # σ of the noise executed on top of the expert's action (the clean one is cloned)
    demos: int = -1  # expert demonstrations to collect (-1: the definition's count for the *_bc ablations)
    demo_tries: int = 30  # expert episodes tried at most per 10 demonstrations wanted
    exploration_noise: float = 0.1
    ucb_c: float = 1.0  # exploration weight c of the UCB over start grasps (cip, cip_bc)
    action_frame: ActionFrame = TRAINING_FRAME  # axes the 13-D action is read in: the hand's (tcp), the hand's alike for both wrist rolls (grip), the robot base's (world)
    observation_frame: ObservationFrame = "base"  # frame π observes the TCP and handle in: the robot base's (base), the part's mirrored for its hinge side (part)
    observation_joints: bool = True  # π also observes the arm's joint angles and velocities (they have no mirror image)
    batch_size: int = 256
    demo_batch_size: int = 64
    buffer_size: int = 200_000
    updates_per_step: int = 1
    grasp_start_shaping: bool = RewardConfig.grasp_start_shaping  # reward shaping Φ from a grasp start too
    threads: int = 1  # torch threads: 1 lets two runs share this machine's 2 cores
    progress: bool = True  # a progress bar, and one stderr line per stage before it
    td3: TD3Config = field(default_factory=TD3Config)

    def __post_init__(self) -> None:
        self.definition(), ablation(self.ablation)
        for name in ("episodes", "eval_every", "eval_episodes", "checkpoint_every", "batch_size", "threads"):
            require(getattr(self, name) >= 1, name, "expected at least 1")
        require(self.demos >= -1, "demos", "expected -1 (the ablation's count) or a count")
        require(self.ucb_c >= 0.0, "ucb_c", "expected a non-negative exploration weight")
        require(self.eval_every % self.checkpoint_every == 0, "eval_every",
                f"expected a multiple of {option_name('checkpoint_every')} ({self.checkpoint_every})")

    def definition(self) -> Task:
        """The skill to train: ``--task``, or ``--skill`` of ``--domain`` (checked: a bad one trains nothing)."""
        return resolve_task(self.task, self.domain, self.skill, self.definitions)

    @property
    def observation(self) -> ObservationReading:
        """What π observes, as the skill file will record it."""
        return ObservationReading(self.observation_frame, observation_names(self.observation_joints))

    @property
    def reward(self) -> RewardConfig:
        return RewardConfig(gamma=self.td3.gamma, grasp_start_shaping=self.grasp_start_shaping)


__all__ = ["TrainArgs"]
