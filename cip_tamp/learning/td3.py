"""TD3 (Fujimoto et al. 2018) with a behaviour-cloning loss behind a Q-filter (Nair et al. 2018).

Critic: twin Q networks regress to r + γᵐ(1 − done) min_i Q'_i(s′, clip(π'(s′) + clip(ε, −c, c), −1, 1)),
ε ~ N(0, σ̃²) (target policy smoothing), where a transition spans m env steps (``n_step``, r the
discounted sum of its rewards; :mod:`cip_tamp.learning.nstep`). Actor, every ``policy_delay`` critic steps:
    L_π = −λ_RL mean Q₁(s, π(s)) / mean|Q₁| + λ_BC · mean_demo 1[Q₁(s_d, a_d) > Q₁(s_d, π(s_d))] ‖π(s_d) − a_d‖²
The Q-filter keeps cloning a demonstrated action only where the critic rates it above the policy's own,
so poor demonstrations stop pulling the policy once it is better; dividing the RL term by mean|Q| (as in
TD3+BC) keeps λ_BC meaningful whatever the reward scale. Then Polyak averaging of all targets. The critics
normalise their hidden layers (``critic_layer_norm``): fewer runs fall back after learning.
Before the first episode, and for the first ``bc_warmup_steps`` env steps, the trainer updates the actor
with plain BC (``bc_only``) while the critic learns: a critic that has seen only the demonstrations
rates the policy's own actions above the demonstrated ones almost everywhere, so the filter switches BC
off and the policy drifts from the demonstrations within a few episodes. Even after the warm-up the
critic over-rates π, so the RL term is weighted down (λ_RL, as Nair et al. did) -- which alone does
nothing where the filter is off everywhere, since Adam rescales a lone gradient -- and a small
unfiltered BC anchor (λ_A) stays on: where the filter drops BC, π then sits ≈ λ_RL/(2λ_A) action units
from the demonstration instead of drifting. The figures behind each choice: docs/learning.md.
    L_π += λ_A · mean_demo ‖π(s_d) − a_d‖²
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Literal

import numpy as np
import torch
from torch import nn

from cip_tamp.cip.mlp_policy import Actor, mlp
from cip_tamp.learning.replay import Batch
from cip_tamp.schema import require

DeployedActor = Literal["averaged", "online"]


@dataclass(frozen=True)
class TD3Config:
    hidden: tuple[int, ...] = (256, 256)
    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    gamma: float = 0.99
    # env steps summed per transition before the critic bootstraps, and a second, shorter window written
    # beside each one, so the critic learns the average of a 10- and a 5-step target: what keeps hold of
    # a turning handle pays off steps later, the short window still sees a first pull (docs/learning.md)
    n_step: int = 10  # env steps summed per transition (n-step returns)
    short_step: int = 5  # env steps of a second transition written beside each n-step one; 0 or >= n-step: none
    tau: float = 0.005  # Polyak rate of the targets
    policy_noise: float = 0.2  # target smoothing σ̃
    noise_clip: float = 0.5
    policy_delay: int = 2
    rl_weight: float = 0.1  # λ_RL on the normalised Q term when there is BC (Nair et al.: 1e-3)
    bc_anchor: float = 1.0  # weight of an unfiltered BC term that bounds the drift where the filter is off
    # layer norm before each hidden ReLU of the critics (Ball et al. 2023, against over-estimated values):
    # fewer runs fall back after learning (measured in docs/learning.md)
    critic_layer_norm: bool = True  # normalise the critics' hidden layers
    bc_weight: float = 10.0  # λ_BC; 0 switches BC off. Large: the RL term (≈1 per unit action) then
    # moves π only ≈ 1/(2λ) from a kept demo action while the critic is still poor
    deployed_actor: DeployedActor = "averaged"  # actor evaluated and saved as the skill: the Polyak average of the actor's weights (the target actor) or the last online one

    def __post_init__(self) -> None:
        require(len(self.hidden) >= 1 and all(h > 0 for h in self.hidden), "hidden", "expected positive layer sizes")
        require(0.0 < self.gamma <= 1.0, "gamma", "expected a discount in (0, 1]")
        require(0.0 < self.tau <= 1.0, "tau", "expected a Polyak rate in (0, 1]")
        require(self.policy_delay >= 1, "policy_delay", "expected at least 1")
        require(self.n_step >= 1, "n_step", "expected at least 1 env step per transition")
        require(self.short_step >= 0, "short_step", "expected 0 (none) or a positive number of env steps")
        require(self.bc_weight >= 0.0, "bc_weight", "expected a non-negative weight")
        require(self.rl_weight > 0.0, "rl_weight", "expected a positive weight")
        require(self.bc_anchor >= 0.0, "bc_anchor", "expected a non-negative weight")


class Critic(nn.Module):
    """Twin Q(s, a)."""

    def __init__(self, obs_dim: int, action_dim: int, hidden: tuple[int, ...], layer_norm: bool = False) -> None:
        super().__init__()
        self.q1 = mlp([obs_dim + action_dim, *hidden, 1], layer_norm=layer_norm)
        self.q2 = mlp([obs_dim + action_dim, *hidden, 1], layer_norm=layer_norm)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        x = torch.cat([obs, action], dim=-1)
        return self.q1(x), self.q2(x)


def q_filter(q_demo: torch.Tensor, q_policy: torch.Tensor) -> torch.Tensor:
    """1 where the demonstrated action's Q beats the policy's (Nair et al. 2018), else 0."""
    return (q_demo > q_policy).float()


def bc_loss(pi_demo: torch.Tensor, a_demo: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean over the demo batch of ``mask · ‖π(s_d) − a_d‖²`` (masked samples count as zero)."""
    return (mask.view(-1) * ((pi_demo - a_demo) ** 2).sum(dim=-1)).mean()


def _tensors(batch: Batch) -> list[torch.Tensor]:
    return [torch.as_tensor(x) for x in batch]


class TD3:
    """Networks, targets and optimisers; :meth:`update` does one critic step (and maybe an actor step)."""

    def __init__(self, obs_dim: int, action_dim: int, config: TD3Config = TD3Config()) -> None:
        self.config = config
        self.actor = Actor(obs_dim, action_dim, config.hidden)
        self.critic = Critic(obs_dim, action_dim, config.hidden, config.critic_layer_norm)
        self.actor_target, self.critic_target = copy.deepcopy(self.actor), copy.deepcopy(self.critic)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=config.actor_lr)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=config.critic_lr)
        self.updates = 0

    @property
    def deployed(self) -> Actor:
        """The actor a trained skill acts with (``deployed_actor``): by default the target actor, the
        Polyak average of the online actor's weights over its last ~1/τ steps. Why: the online actor
        swings from one evaluation to the next; the average moves slowly, and it is the actor the
        critics' targets already trust."""
        return self.actor_target if self.config.deployed_actor == "averaged" else self.actor

    def act(self, obs: np.ndarray, deployed: bool = False) -> np.ndarray:
        """π(obs): the online actor (what exploration perturbs), or with ``deployed`` the :attr:`deployed` one."""
        net = self.deployed if deployed else self.actor
        with torch.no_grad():
            return net(torch.as_tensor(obs, dtype=torch.float32)[None])[0].numpy()

    def update(self, batch: Batch, demo: Batch | None = None, bc_only: bool = False) -> dict[str, float]:
        """One critic step, and every ``policy_delay`` an actor step; ``bc_only`` (pre-training on the
        demonstrations, while the critic knows nothing yet) makes that actor step plain behaviour cloning."""
        cfg = self.config
        obs, action, reward, next_obs, done = _tensors(batch[:5])
        discount = cfg.gamma if batch.steps is None else cfg.gamma ** torch.as_tensor(batch.steps)
        with torch.no_grad():
            noise = (torch.randn_like(action) * cfg.policy_noise).clamp(-cfg.noise_clip, cfg.noise_clip)
            next_action = (self.actor_target(next_obs) + noise).clamp(-1.0, 1.0)
            target = reward + discount * (1.0 - done) * torch.min(*self.critic_target(next_obs, next_action))
        q1, q2 = self.critic(obs, action)
        critic_loss = nn.functional.mse_loss(q1, target) + nn.functional.mse_loss(q2, target)
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        self.updates += 1
        stats = {"critic_loss": float(critic_loss.detach())}
        if self.updates % cfg.policy_delay == 0:
            stats.update(self._actor_step(obs, demo, bc_only))
            self._soft_update()
        return stats

    def _actor_step(self, obs: torch.Tensor, demo: Batch | None, bc_only: bool = False) -> dict[str, float]:
        cfg = self.config
        if bc_only:
            loss = torch.zeros(())
        else:
            q = self.critic(obs, self.actor(obs))[0]
            weight = cfg.rl_weight if demo is not None and cfg.bc_weight > 0 else 1.0  # λ_RL balances BC only
            loss = -weight * q.mean() / q.abs().mean().detach().clamp_min(1e-6)
        stats = {}
        if demo is not None and (cfg.bc_weight > 0 or bc_only):
            d_obs, d_action = torch.as_tensor(demo.obs), torch.as_tensor(demo.action)
            pi_demo = self.actor(d_obs)
            with torch.no_grad():
                mask = (torch.ones(len(d_obs), 1) if bc_only
                        else q_filter(self.critic(d_obs, d_action)[0], self.critic(d_obs, pi_demo)[0]))
            bc = bc_loss(pi_demo, d_action, mask)
            loss = loss + (1.0 if bc_only else cfg.bc_weight) * bc
            if not bc_only and cfg.bc_anchor > 0:
                loss = loss + cfg.bc_anchor * bc_loss(pi_demo, d_action, torch.ones_like(mask))
            stats = {"bc_loss": float(bc.detach()), "q_filter_kept": float(mask.mean())}
        self.actor_opt.zero_grad()
        loss.backward()
        self.actor_opt.step()
        return {"actor_loss": float(loss.detach()), **stats}

    def _soft_update(self) -> None:
        with torch.no_grad():
            for net, target in ((self.actor, self.actor_target), (self.critic, self.critic_target)):
                for p, tp in zip(net.parameters(), target.parameters()):
                    tp.mul_(1.0 - self.config.tau).add_(self.config.tau * p)

    def state_dict(self) -> dict[str, dict]:
        """Every network and optimiser (torch state dicts: loadable with ``weights_only=True``)."""
        return {"actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
                "actor_target": self.actor_target.state_dict(), "critic_target": self.critic_target.state_dict(),
                "actor_opt": self.actor_opt.state_dict(), "critic_opt": self.critic_opt.state_dict(),
                "updates": self.updates}

    def load_state_dict(self, state: dict) -> None:
        for name in ("actor", "critic", "actor_target", "critic_target", "actor_opt", "critic_opt"):
            getattr(self, name).load_state_dict(state[name])
        self.updates = int(state["updates"])
