"""The Gymnasium environment family: registration, Gymnasium's env checker, head vs teleport starts,
the scripted expert, the evaluation's grasp ranking, and SB3's TD3 training one of our envs
(ecosystem compatibility)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

from cip_tamp.cip.initiation import ranked_by_success, smoothed_success
from cip_tamp.errors import UnknownNameError
from cip_tamp.learning import ABLATIONS, TASKS, CipEnv, RewardConfig, env_id, register_envs
from cip_tamp.learning.experts import ArticulationExpert

torch.set_num_threads(1)
IDS = register_envs()


def test_every_task_and_ablation_is_registered_with_a_versioned_id():
    assert len(IDS) == len(TASKS) * len(ABLATIONS)
    assert env_id("open_door", "cip_bc") == "cip_tamp/open_door-cip_bc-v1" and "cip_tamp/open_door-cip_bc-v1" in IDS


def test_the_time_limit_is_in_the_registration():
    """``max_episode_steps`` is the env's own horizon: the task's, twice that from home (``e2e``)."""
    assert gym.spec(env_id("door", "cip")).max_episode_steps == TASKS["door"].horizon
    assert gym.spec(env_id("door", "e2e")).max_episode_steps == 2 * TASKS["door"].horizon


def test_the_old_version_points_to_the_new_one():
    """-v0 read actions in the robot base's axes; asking for it names the id to use instead."""
    with pytest.raises(gym.error.DeprecatedEnv, match="cip_tamp/door-cip-v1"):
        gym.make("cip_tamp/door-cip-v0")


def _fresh_python(code: str) -> subprocess.CompletedProcess:
    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, env=env,
                          timeout=120)


@pytest.mark.slow
def test_gymnasium_finds_the_ids_without_a_register_call():
    """``module:id`` makes gymnasium import the learning module, and importing it registers every id."""
    done = _fresh_python("import gymnasium as gym; env = gym.make('cip_tamp.learning:cip_tamp/slide-cip-v1'); "
                         "print(type(env.unwrapped).__name__, env.spec.max_episode_steps); env.close(); "
                         "print(gym.spec('cip_tamp/door-e2e-v1').id)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["CipEnv", str(TASKS["slide"].horizon), "cip_tamp/door-e2e-v1"]


@pytest.mark.slow
def test_gymnasium_make_works_after_import_cip_tamp():
    """The usual order of a Gymnasium program: ``import gymnasium``, then the package that brings envs."""
    done = _fresh_python("import gymnasium as gym; import cip_tamp; env = gym.make('cip_tamp/slide-cip-v1'); "
                         "print(env.spec.max_episode_steps); env.close()")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(TASKS["slide"].horizon)]


def test_importing_cip_tamp_alone_imports_neither_gymnasium_nor_learning():
    done = _fresh_python("import sys, cip_tamp; print('gymnasium' in sys.modules, 'cip_tamp.learning' in sys.modules)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "False"]


def test_rgb_array_render_is_a_camera_image_of_the_scene():
    env = gym.make(env_id("door", "cip"), render_mode="rgb_array")
    try:
        assert env.metadata["render_modes"] == ["rgb_array"]
        env.reset(seed=0)
        before = env.render()
        assert before.shape == (240, 320, 3) and before.dtype == np.uint8
        assert before.std() > 5  # a scene, not a blank frame
        pull = np.zeros(13, dtype=np.float32)
        pull[[2, 8, 12]] = -1.0, 1.0, 1.0
        for _ in range(10):
            env.step(pull)
        assert np.abs(env.render().astype(int) - before).sum() > 0  # the arm moved: the image follows
    finally:
        env.close()


def test_without_a_render_mode_render_returns_none():
    env = gym.make(env_id("slide", "cip"))
    try:
        env.reset(seed=0)
        with pytest.warns(UserWarning, match="render_mode='rgb_array'"):
            assert env.render() is None
    finally:
        env.close()


def test_unknown_names_suggest_the_close_one():
    with pytest.raises(UnknownNameError, match="Did you mean 'drawer'"):
        CipEnv("drawr", "cip")


@pytest.mark.slow
@pytest.mark.parametrize("eid", IDS)
def test_gymnasium_env_checker_passes(eid):
    env = gym.make(eid)
    try:
        check_env(env.unwrapped, skip_render_check=True)  # the render check makes a second env: see below
        obs, _ = env.reset(seed=3)
        assert env.observation_space.contains(obs) or np.all(np.isfinite(obs))
    finally:
        env.close()


@pytest.mark.parametrize("eid", [env_id("door", "cip"), env_id("slide", "e2e")])
def test_gymnasium_env_checker_passes_with_rendering(eid):
    env = gym.make(eid, render_mode="rgb_array")
    try:
        check_env(env.unwrapped)  # also makes one env per declared render mode from the spec and renders it
    finally:
        env.close()


@pytest.fixture(scope="module")
def door_env():
    env = CipEnv("door", "cip")
    yield env
    env.close()


def test_head_and_teleport_reach_the_same_start_state(door_env):
    head = CipEnv("door", "cip", start_mode="head")
    try:
        for seed in (0, 1):
            obs_t, info_t = door_env.reset(options={"scene_seed": 100 + seed})
            tcp_t, held_t = door_env.world.proprioception().X_WT.translation, door_env.held()
            obs_h, info_h = head.reset(options={"scene_seed": 100 + seed})
            tcp_h, held_h = head.world.proprioception().X_WT.translation, head.held()
            assert info_t["grasp"] == info_h["grasp"]
            assert held_t and held_h
            assert np.linalg.norm(tcp_t - tcp_h) < 0.005  # m
            assert abs(obs_t[-4] - obs_h[-4]) < 1e-3  # the part has not moved in either
    finally:
        head.close()


def test_training_starts_are_grasps_the_executor_head_can_plan():
    """The kitchen door's training starts (teleported) are grasps the executor's head plans to from
    home -- transit, joint-limit margin and straight approach -- ending in the same configuration."""
    from cip_tamp.motion import plan_head

    env = CipEnv("open_door", "cip")
    try:
        assert len(env.initiation.grasps) == 12  # roll x tilt at two pitches
        home = np.asarray(env.world.robot.spec.home, dtype=float)
        for seed in range(3):
            env.reset(options={"scene_seed": seed})
            allowed = frozenset({f"{env.scene_object.name}/{env.part.handle_link}"})
            head = plan_head(env.planning_scene(), home, env.grasp.X_WG, env.profile, allowed, seed)
            X_WT = env.loop.model.forward_kinematics(env.grasp.q)
            assert np.linalg.norm(X_WT.translation - env.grasp.X_WG.translation) < 1e-3
            assert env.loop.model.forward_kinematics(head.q_grasp).isApprox(X_WT, 1e-3)
    finally:
        env.close()


def test_the_expert_opens_the_door_from_the_grasp_training_settles_on():
    """A demonstrator, not a policy: some grasps defeat it (the hand slips), so test it from the door's
    best candidate (roll π, tilt 0.4, pitch 0.3: what the initiation sets of the door's runs prefer)
    -- it must open the door in most scenes."""
    env = CipEnv("door", "cip", learn_initiation=False)  # evaluation choice: the best smoothed success
    best = 11
    env.initiation.bandit.successes[best] = env.initiation.bandit.tries[best] = 1
    expert, outcomes = ArticulationExpert(env), []
    try:
        for seed in range(3):
            _, info = env.reset(options={"scene_seed": seed})
            assert info["grasp"] == best
            expert.reset()
            for _ in range(env.horizon):
                _, _, terminated, truncated, step = env.step(expert())
                if terminated or truncated:
                    break
            outcomes.append(step["success"] and env.task.success_test(step["fraction"]))
    finally:
        env.close()
    assert sum(outcomes) >= 2, outcomes


@pytest.mark.slow
def test_sigma_keeps_a_wrist_off_its_limit_while_the_hand_holds_the_handle():
    """A saturated action, as an early actor sends, from the door's grasp 11: the held handle closes
    the chain and the task's torque on the other joints used to drive joint 5 through σ2's restoring
    torque to B's 5° margin (scenes 0, 2, 3). σ must stop it there. (The action is in world axes, where
    it was recorded.)"""
    env = CipEnv("door", "cip", learn_initiation=False, action_frame="world")
    env.initiation.bandit.successes[11] = env.initiation.bandit.tries[11] = 1
    action = np.array([-0.78, -0.7, 0.96, 0.66, -0.28, -0.94, -0.47, 0.1, 0.93, -0.95, 0.44, 0.92, 1.0])
    try:
        for scene in (0, 2, 3):
            _, info = env.reset(options={"scene_seed": scene})
            assert info["grasp"] == 11
            for _ in range(40):
                _, _, terminated, truncated, step = env.step(action)
                if terminated or truncated:
                    break
            assert step["reason"] != "joint_limit", step["detail"]
            assert env.loop.safety.counters.restoring > 0  # the wrist did reach σ2: σ was tested
    finally:
        env.close()


def test_sigma_refuses_a_release_of_the_held_handle_and_the_no_safety_ablation_lets_go(door_env):
    """An actor that opens its hand mid-task: with σ the hand stays closed and the refusals are counted
    as interventions; without σ (``head``) the fingers open and B ends the episode on contact lost."""
    release = np.zeros(13)
    release[12] = -1.0
    no_safety = CipEnv("door", "head")
    try:
        for env, kept in ((door_env, True), (no_safety, False)):
            env.reset(options={"scene_seed": 100})
            assert env.held()
            for _ in range(15):
                _, _, terminated, truncated, info = env.step(release)
                if terminated or truncated:
                    break
            assert env.held() is kept
            refused = env.loop.safety.counters.release_refused
            if kept:
                assert info["reason"] == "running" and refused == 15 and info["interventions"] >= refused
            else:
                assert info["reason"] == "contact_lost" and refused == 0
    finally:
        no_safety.close()


def test_a_grasp_start_is_rewarded_for_progress_alone_unless_shaping_is_asked_for(door_env):
    """From a grasp Φ ≡ 0, so a pull that slips off costs nothing beyond the progress it forgoes;
    ``grasp_start_shaping`` brings Φ back (it is what every start at home has)."""
    pull = np.zeros(13)
    pull[[2, 8, 12]] = -1.0, 1.0, 1.0  # back along the approach axis, stiff
    shaped = CipEnv("door", "cip", reward_config=RewardConfig(grasp_start_shaping=True))
    try:
        for env, has_phi in ((door_env, False), (shaped, True)):
            env.reset(options={"scene_seed": 100})
            before = env.fraction()
            _, r, *_ = env.step(pull)
            progress = env.reward_config.progress * (env.fraction() - before)
            assert env.shaped is has_phi
            assert (abs(r - progress) < 1e-9) is not has_phi
    finally:
        shaped.close()
    home = CipEnv("door", "e2e")
    try:
        assert home.shaped  # from home Φ guides the hand to the handle
    finally:
        home.close()


def test_stable_baselines3_td3_trains_one_of_our_envs(tmp_path):
    from stable_baselines3 import TD3 as SB3TD3

    env = gym.make("cip_tamp/slide-cip-v1")
    try:
        model = SB3TD3("MlpPolicy", env, learning_starts=20, train_freq=1, batch_size=16, seed=0, verbose=0,
                       policy_kwargs={"net_arch": [32, 32]})
        model.learn(total_timesteps=40)
        model.save(tmp_path / "sb3_td3")
        action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
        assert env.action_space.contains(action)
    finally:
        env.close()


def test_evaluation_starts_from_the_grasp_with_evidence_not_the_barely_tried_one():
    """While a skill rarely succeeds, a grasp tried once and failed must not outrank one that has
    succeeded once in 14: rates shrink towards the skill's own success rate, not towards 1/2."""
    successes, tries = np.array([0, 1, 0, 0]), np.array([1, 14, 20, 0])
    assert ranked_by_success(successes, tries, [0, 1, 2, 3])[0] == 1
    rate = smoothed_success(successes, tries)
    assert np.isclose(rate[3], 1 / 35)  # untried: the overall rate, 1 success in 35 tries
    assert np.allclose(smoothed_success(np.zeros(3), np.zeros(3)), 0.5)  # nothing tried: Laplace


def test_the_grip_frame_reads_up_the_bar_from_either_wrist_roll():
    """In the grip frame +x is up the handle's bar whichever wrist roll the start grasp has, so what a
    policy learns from one roll is the same action from the other; in the hand's own axes (tcp) it is
    the opposite one. Read from the target the controller holds at each start."""
    up_the_bar = np.zeros(13)
    up_the_bar[0], up_the_bar[12] = 1.0, 1.0
    along: dict[tuple[str, bool], list[float]] = {}
    for frame in ("grip", "tcp"):
        env = CipEnv("door", "mv", action_frame=frame)  # mv: uniform over the start grasps
        try:
            for seed in range(8):
                env.reset(seed=seed, options={"scene_seed": 100 + seed})
                mirrored_roll = env.grasp.params[0] > 1.0  # roll π
                assert env.phase.mirrored is mirrored_roll
                bar = env.world.link_pose(env.scene_object.name, env.part.handle_link).rotation[:, 2]
                X_WT = env.world.proprioception().X_WT
                target = env.loop.step(up_the_bar, reading=env.reading, holding=True,
                                       mirrored=env.phase.mirrored).target
                along.setdefault((frame, mirrored_roll), []).append((target.X_WD.translation - X_WT.translation) @ bar)
        finally:
            env.close()
    assert set(along) == {("grip", False), ("grip", True), ("tcp", False), ("tcp", True)}
    assert min(along["grip", False] + along["grip", True] + along["tcp", False]) > 0.02  # of 0.025 m
    assert max(along["tcp", True]) < -0.02
