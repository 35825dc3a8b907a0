"""Learning CIP policies: the Gymnasium env family (task × ablation), TD3 with BC + Q-filter, scripted
experts for demonstrations, the trainer (checkpoints, exact resume, metrics), skill export, plots, sweeps.

Importing it registers the environments with Gymnasium (as does ``import cip_tamp`` after ``import gymnasium``);
``gymnasium.make("cip_tamp.learning:<id>")``
imports it for you (Gymnasium >= 1.0 loads no plugin entry points, so there is no import-free way)."""

from cip_tamp.action_config import ACTION_NAMES
from cip_tamp.cip.observation import OBSERVATION_NAMES
from cip_tamp.learning.envs import CipEnv, env_id, register_envs
from cip_tamp.learning.experts import ArticulationExpert
from cip_tamp.learning.replay import Batch, ReplayBuffer
from cip_tamp.learning.rewards import RewardConfig
from cip_tamp.learning.rollout import evaluate_policy
from cip_tamp.learning.skill_io import save_trained_skill, skill_spec
from cip_tamp.learning.tasks import ABLATIONS, TASKS, Ablation, Task, ablation, task
from cip_tamp.learning.td3 import TD3, TD3Config, bc_loss, q_filter
from cip_tamp.learning.trainer import RunState, TrainArgs, Trainer, train

register_envs()  # gymnasium.make("cip_tamp/<task>-<ablation>-v1") works once this module is imported

__all__ = [
    "ABLATIONS", "ACTION_NAMES", "OBSERVATION_NAMES", "TASKS", "TD3", "Ablation", "ArticulationExpert", "Batch",
    "CipEnv", "ReplayBuffer", "RewardConfig", "RunState", "TD3Config", "Task", "TrainArgs", "Trainer",
    "ablation", "bc_loss", "env_id", "evaluate_policy", "q_filter", "register_envs", "save_trained_skill",
    "skill_spec", "task", "train",
]
