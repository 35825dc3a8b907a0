"""π of a learned skill: the MLP its ``components.policy`` describes, loaded with the saved weights.

Why in ``cip``: a loaded skill is a CIP, and running it needs its network, not the code that trained it;
the trainer (``learning.td3``) builds its actor from this same class, so the state dict it saves is the
one bound here. Importing this module imports torch: the executor does so only when a π is run.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import torch
from torch import nn

from cip_tamp.cip.skill_file import Skill
from cip_tamp.errors import CipTampError


def mlp(sizes: list[int], out_activation: nn.Module | None = None, layer_norm: bool = False) -> nn.Sequential:
    """Linear layers with ReLUs between them; ``layer_norm`` normalises each hidden layer before its ReLU."""
    layers: list[nn.Module] = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2:
            layers += [nn.LayerNorm(sizes[i + 1]), nn.ReLU()] if layer_norm else [nn.ReLU()]
    if out_activation is not None:
        layers.append(out_activation)
    return nn.Sequential(*layers)


class Actor(nn.Module):
    """π(s) ∈ [−1, 1]^n: an MLP with a tanh output (the action's own range)."""

    def __init__(self, obs_dim: int, action_dim: int, hidden: tuple[int, ...]) -> None:
        super().__init__()
        self.net = mlp([obs_dim, *hidden, action_dim], nn.Tanh())

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(obs)


class MlpPolicy:
    """π of a loaded skill: observation (``spec.observation`` order) → action, deterministic."""

    def __init__(self, actor: Actor) -> None:
        self.actor = actor.eval()

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return self.actor(torch.as_tensor(observation, dtype=torch.float32)[None])[0].numpy()


def bind_policy(skill: Skill) -> Skill:
    """The skill with its MLP built from ``components.policy`` and loaded with the saved weights."""
    cfg = skill.spec.components.get("policy", {})
    if cfg.get("kind") != "mlp" or skill.weights is None:
        raise CipTampError(f"skill '{skill.spec.name}' has no MLP policy weights to bind")
    actor = Actor(skill.spec.observation.dim, skill.spec.action.dim, tuple(cfg["hidden"]))
    actor.load_state_dict(skill.weights)
    return dataclasses.replace(skill, policy=MlpPolicy(actor))
