"""TD3 (+ BC, Q-filter), the replay buffer and the UCB over grasps, without the simulator."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import torch

from cip_tamp.learning.grasps import NoReachableGrasp, candidate_params, choose_reachable, object_grasps
from cip_tamp.learning.nstep import NStepWriter
from cip_tamp.learning.replay import Batch, ReplayBuffer
from cip_tamp.learning.rewards import RewardConfig, potential, reward
from cip_tamp.learning.td3 import TD3, TD3Config, bc_loss, q_filter
from cip_tamp.scene import Box, Link, Shape, pose
from cip_tamp.schema import InvalidField

torch.set_num_threads(1)  # two threads on a busy 2-core machine are ~70x slower per update


def test_q_filter_keeps_bc_only_where_the_demo_action_is_better():
    q_demo = torch.tensor([[1.0], [0.0], [2.0], [-1.0]])
    q_policy = torch.tensor([[0.5], [0.5], [2.0], [-2.0]])
    mask = q_filter(q_demo, q_policy)
    assert mask.view(-1).tolist() == [1.0, 0.0, 0.0, 1.0]  # ties do not clone
    pi, a = torch.zeros(4, 2), torch.ones(4, 2)
    assert float(bc_loss(pi, a, mask)) == pytest.approx(2.0 * 2 / 4)


def test_q_filter_drops_bc_gradient_where_the_policy_is_better():
    torch.manual_seed(0)
    agent = TD3(2, 1, TD3Config(hidden=(16,), policy_delay=1, bc_weight=1.0))
    for p in agent.critic.q1.parameters():  # a critic that prefers a = +1 everywhere
        torch.nn.init.zeros_(p)
    with torch.no_grad():
        agent.critic.q1[-1].weight[0, 2] = 1.0  # Q1 = a (obs dim 2, action dim 1)
    obs = np.zeros((8, 2), np.float32)
    demo = Batch(obs, -np.ones((8, 1), np.float32), np.zeros((8, 1), np.float32), obs, np.zeros((8, 1), np.float32))
    stats = agent._actor_step(torch.as_tensor(obs), demo)
    assert stats["q_filter_kept"] == 0.0  # the demo's a = -1 is worse than whatever π(s) > -1 gives


def test_replay_buffer_wraps_and_restores():
    buf = ReplayBuffer(2, 1, capacity=3)
    for i in range(5):
        buf.add(np.full(2, i), np.full(1, i), float(i), np.full(2, i + 1), i == 4)
    assert len(buf) == 3 and sorted(buf.reward.ravel().tolist()) == [2.0, 3.0, 4.0]
    other = ReplayBuffer(2, 1, capacity=3)
    other.load_state(buf.state())
    rng_a, rng_b = np.random.default_rng(1), np.random.default_rng(1)
    assert all(np.array_equal(x, y) for x, y in zip(buf.sample(rng_a, 4), other.sample(rng_b, 4)))


def _filled(n: int, rewards: list[float], terminated: bool, short: int = 0) -> ReplayBuffer:
    buf = ReplayBuffer(1, 1, 100)
    writer = NStepWriter(buf, n, gamma=0.5, short=short)
    for t, r in enumerate(rewards):
        writer.add(np.full(1, t), np.full(1, t), r, np.full(1, t + 1), terminated and t == len(rewards) - 1)
    writer.end_episode()
    return buf


def test_n_step_transitions_sum_rewards_and_stop_at_the_episode_end():
    buf = _filled(3, [1.0, 2.0, 4.0, 8.0], terminated=True)  # γ = 0.5
    assert len(buf) == 4 and buf.obs.ravel()[:4].tolist() == [0, 1, 2, 3]
    assert buf.reward.ravel()[:4].tolist() == [1 + 1 + 1, 2 + 2 + 2, 4 + 4, 8]
    assert buf.next_obs.ravel()[:4].tolist() == [3, 4, 4, 4]  # a terminal step closes every open window
    assert buf.steps.ravel()[:4].tolist() == [3, 3, 2, 1] and buf.done.ravel()[:4].tolist() == [0, 1, 1, 1]
    cut = _filled(3, [1.0, 2.0, 4.0, 8.0], terminated=False)  # the horizon: the short windows bootstrap
    assert cut.steps.ravel()[:4].tolist() == [3, 3, 2, 1] and cut.done.ravel()[:4].tolist() == [0, 0, 0, 0]
    one = _filled(1, [1.0, 2.0], terminated=True)  # n = 1 is the plain one-step buffer
    assert one.reward.ravel()[:2].tolist() == [1.0, 2.0] and one.steps.ravel()[:2].tolist() == [1, 1]


def test_a_short_window_is_written_beside_each_long_one_that_spans_more_steps():
    buf = _filled(3, [1.0, 2.0, 4.0, 8.0], terminated=True, short=1)  # γ = 0.5; pairs (short, long) per step
    assert buf.obs.ravel()[:len(buf)].tolist() == [0, 0, 1, 1, 2, 2, 3]  # the last window spans 1 step: no pair
    assert buf.steps.ravel()[:7].tolist() == [1, 3, 1, 3, 1, 2, 1]
    assert buf.reward.ravel()[:7].tolist() == [1, 3, 2, 6, 4, 8, 8]
    assert buf.next_obs.ravel()[:7].tolist() == [1, 3, 2, 4, 3, 4, 4]  # the short one bootstraps mid-episode
    assert buf.done.ravel()[:7].tolist() == [0, 0, 0, 1, 0, 1, 1]
    # a short window as long as the long one adds nothing: --td3-n-step 5 alone is 5-step returns
    same, alone = (_filled(3, [1.0, 2.0, 4.0, 8.0], terminated=True, short=s).state() for s in (3, 0))
    assert all(np.array_equal(same[k], alone[k]) for k in alone)
    with pytest.raises(InvalidField, match="short_step"):
        TD3Config(short_step=-1)


def test_the_critic_bootstraps_with_gamma_to_the_steps_a_transition_spans():
    agent = TD3(1, 1, TD3Config(hidden=(4,), gamma=0.5, policy_noise=0.0, critic_lr=1e-9))
    for net in (agent.critic_target.q1, agent.critic_target.q2):  # Q' = 1 everywhere
        for p in net.parameters():
            torch.nn.init.zeros_(p)
        with torch.no_grad():
            net[-1].bias.fill_(1.0)
    for p in agent.critic.parameters():  # Q = 0 everywhere, so the loss is 2 · mean(target²)
        torch.nn.init.zeros_(p)
    ones = np.ones((2, 1), np.float32)
    batch = Batch(ones, ones, 0 * ones, ones, 0 * ones, np.array([[1.0], [3.0]], np.float32))
    loss = agent.update(batch)["critic_loss"]
    assert loss == pytest.approx(2 * (0.5 ** 2 + 0.125 ** 2) / 2)


@pytest.mark.parametrize("n_step, short_step, layer_norm", [(1, 0, False), (3, 0, False), (5, 0, True), (10, 5, True)])
def test_td3_learns_a_tiny_control_problem(n_step: int, short_step: int, layer_norm: bool):
    """Drive x to 0: x' = x + 0.2 a, r = -x'^2, 20-step episodes; a random policy scores about -5."""
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    agent = TD3(1, 1, TD3Config(hidden=(64, 64), actor_lr=1e-3, critic_lr=1e-3, gamma=0.9, n_step=n_step,
                                short_step=short_step, critic_layer_norm=layer_norm))
    assert any(isinstance(m, torch.nn.LayerNorm) for m in agent.critic.modules()) is layer_norm
    buf = ReplayBuffer(1, 1, 10_000)
    writer = NStepWriter(buf, n_step, agent.config.gamma, short_step)

    def episode(explore: bool) -> float:
        x, ret = rng.uniform(-1, 1, 1).astype(np.float32), 0.0
        for t in range(20):
            a = rng.uniform(-1, 1, 1) if explore and len(buf) < 200 else agent.act(x)
            if explore:
                a = np.clip(a + rng.normal(0, 0.1, 1), -1, 1)
            nx = np.clip(x + 0.2 * a, -1.5, 1.5).astype(np.float32)
            r = -float(nx[0] ** 2)
            if explore:
                writer.add(x, a, r, nx, False)
                if len(buf) >= 200:
                    agent.update(buf.sample(rng, 64))
            x, ret = nx, ret + r
        writer.end_episode()
        return ret

    for _ in range(75):
        episode(True)
    scores = [episode(False) for _ in range(10)]
    assert np.mean(scores) > -1.0, scores


def test_potential_based_shaping_telescopes():
    cfg = RewardConfig(gamma=1.0, progress=0.0, success_bonus=0.0)
    phis = [potential(cfg, d, h) for d, h in ((0.3, False), (0.1, False), (0.0, True), (0.05, True))]
    total = sum(reward(cfg, 0.0, 0.0, a, b, False) for a, b in itertools.pairwise(phis))
    assert total == pytest.approx(phis[-1] - phis[0])  # with γ = 1, F sums to Φ(end) − Φ(start)


def test_grasp_choice_skips_unreachable_arms_lazily():
    asked: list[list[int]] = []

    def choose(available: list[int]) -> int:
        asked.append(list(available))
        return available[-1]

    found = choose_reachable(choose, lambda i: "grasp" if i == 2 else None, 4)
    assert found == "grasp" and asked == [[0, 1, 2, 3], [0, 1, 2]]
    with pytest.raises(NoReachableGrasp):
        choose_reachable(choose, lambda i: None, 3)


def test_candidate_grasps_are_distinct_in_the_handle_frame():
    link = Link("h", (Shape(Box((0.02, 0.02, 0.1)), pose()),), 0.1)
    grasps = object_grasps(link)
    assert len(grasps) == len(candidate_params()) and all(g.width == 0.02 for g in grasps)
    poses = {tuple(np.round(g.X_OG.homogeneous.ravel(), 6)) for g in grasps}
    assert len(poses) == len(grasps)
    # the classifier's features fold the two wrist rolls together (the closing axis is sign-normalised)
    assert len({tuple(np.round(g.features(), 6)) for g in grasps}) == len(grasps) // 2
    pitched = object_grasps(link, (0.0, 0.3))
    assert len(pitched) == 2 * len(grasps) and [g.X_OG for g in pitched[:len(grasps)]] == [g.X_OG for g in grasps]
    # a pitched grasp still approaches into the surface (+x) but comes down the bar (towards its -z end)
    approach = pitched[len(grasps) + 1].X_OG.rotation[:, 2]  # roll 0, tilt 0, pitch 0.3
    assert approach[2] < -0.29 and approach[0] > 0.95  # into the surface (+x), coming down the bar
