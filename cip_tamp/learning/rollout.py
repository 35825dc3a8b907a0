"""Episodes: one rollout with any policy, the per-episode scene seeds, and the deterministic evaluation.

Why apart from the trainer: the seeds and the evaluation scenes are what makes two runs comparable
(every run and evaluation uses the same ``EVAL_SEED + i`` scenes) and a resumed run exact; they depend
on no trainer state.
"""

from __future__ import annotations

from cip_tamp.cip.initiation import GraspInitiationSet
from cip_tamp.learning.envs import CipEnv
from cip_tamp.learning.td3 import TD3
from cip_tamp.learning.train_args import TrainArgs

EVAL_SEED = 1_000_000_000  # eval scenes: EVAL_SEED + i, the same for every run and evaluation


def episode_seed(seed: int, episode: int) -> int:
    """Episode ``e`` of run ``seed`` (demonstration tries use negative ``e``); non-negative for Gymnasium."""
    return seed * 1_000_003 + 1000 + episode


def run_episode(env: CipEnv, act, seed: int, options: dict | None = None, on_step=None) -> dict:
    """One episode with ``act(obs) -> action``; ``on_step(obs, a, r, next_obs, terminated)`` sees each step."""
    obs, info = env.reset(seed=seed, options=options)
    ret, steps = 0.0, 0
    while True:
        a = act(obs)
        next_obs, r, terminated, truncated, step_info = env.step(a)
        if on_step is not None:
            on_step(obs, a, r, next_obs, terminated)
        ret, steps, obs = ret + r, steps + 1, next_obs
        if terminated or truncated:
            return {"steps": steps, "return": round(ret, 4), "reason": step_info["reason"],
                    "success": int(step_info["success"]), "fraction": round(step_info["fraction"], 4),
                    "joint_limit": int(step_info["joint_limit"]), "interventions": step_info["interventions"],
                    "grasp": -1 if info["grasp"] is None else info["grasp"]}


def evaluate_policy(agent: TD3, args: TrainArgs, initiation: dict) -> list[dict]:
    """``eval_episodes`` deterministic episodes on fixed scenes; the initiation set is read, not updated."""
    env = CipEnv(args.definition(), args.ablation, start_mode=args.eval_start, learn_initiation=False,
                 reward_config=args.reward, action_frame=args.action_frame, observation=args.observation)
    env.initiation = GraspInitiationSet.from_dict(initiation)
    try:
        return [run_episode(env, lambda obs: agent.act(obs, deployed=True), EVAL_SEED + i)
                for i in range(args.eval_episodes)]
    finally:
        env.close()


__all__ = ["EVAL_SEED", "episode_seed", "evaluate_policy", "run_episode"]
