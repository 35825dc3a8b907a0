"""The Gymnasium environment family: one CIP contact task × one ablation, on the PyBullet world.

Observation (``OBSERVATION_NAMES``, 35 floats, or the entries and frame ``observation`` names, see
:mod:`cip_tamp.cip.observation`): arm joints q (7, rad) and q̇/10 (7), TCP position (3, m,
robot base frame) and orientation (6: the first two columns of R), gripper width (1, m), finger-pad
taxels (2 × 3, N/40), the part's fraction of travel (1; 0 closed, 1 open) and its joint velocity (1),
and the handle's position relative to the TCP (3, m). Action: the 13-D impedance action of
:mod:`cip_tamp.control.action` in [−1, 1], read with the robot's scales and stiffness floor in
``action_frame`` (:data:`~cip_tamp.action_config.TRAINING_FRAME`, the hand's axes, by default; the env's
``reading``). Control at 20 Hz; an episode ends on β (success), on B (joint limit, contact lost, stuck --
terminated) or after the definition's ``horizon`` steps (truncated, 5 s; twice that from home, where the arm must reach
and grasp first).

Registered as ``cip_tamp/<task>-<ablation>-v1`` when :mod:`cip_tamp.learning` is imported (or by
``gymnasium.make("cip_tamp.learning:<id>")``, which imports it), with the horizon as ``max_episode_steps``.
v1: actions are read in the hand's axes by default (v0 read them in the robot base's axes and is no
longer registered). ``render_mode="rgb_array"``: :meth:`CipEnv.render` is a 320x240 overview camera image.

Reset (``options`` may pin ``scene_seed``): a scene drawn from the domain, in the scene file's ``initial``
state (``docs/scenes.md``), the parts the definition's ``setup`` names put over it (in the middle of a
predicate's band, at a fraction, or anywhere in a range drawn anew), then the start: at home with the hand open (``e2e``), or at a grasp on the
handle chosen uniformly or by the initiation set (UCB while ``learn_initiation``, else the grasp with
the best smoothed success rate so far, see
:meth:`~cip_tamp.cip.initiation.GraspInitiationSet.ranked_by_success`), with naive or ranked IK, reached by ``start_mode`` (see :mod:`cip_tamp.learning.head`) and closed. With
``learn_initiation`` each episode's β/B verdict is recorded in the initiation set.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import gymnasium as gym
import numpy as np

from cip_tamp.action_config import ACTION_DIM, GRASP_CLOSE_STEPS, TRAINING_FRAME, ActionFrame, close_action
from cip_tamp.cip.initiation import GraspInitiationSet
from cip_tamp.cip.observation import BASE_READING, ObservationReading
from cip_tamp.cip.runner import PolicyPhase
from cip_tamp.control import (
    ControlLoop,
    FailureConfig,
    Reason,
    SafetyCounters,
    load_control_config,
)
from cip_tamp.learning.grasps import (
    NoReachableGrasp,
    StartGrasp,
    choose_reachable,
    object_grasps,
    start_grasp,
)
from cip_tamp.learning.head import StartMode, move_to_grasp
from cip_tamp.learning.rewards import RewardConfig, potential, progress, reward
from cip_tamp.learning.tasks import ABLATIONS, TASKS, Task, ablation, task
from cip_tamp.motion import MotionPlanningError, PlanningScene, load_profile
from cip_tamp.scene import Link
from cip_tamp.world import World, WorldConfig
from cip_tamp.world.recorder import overview_camera

HOME_HORIZON_FACTOR = 2  # a start at home must also reach and grasp: twice the steps (the expert needs ~55)
SCENE_DRAWS = 20  # scene draws tried before giving up on finding a reachable grasp
ENV_VERSION = 1  # bumped whenever an env's behaviour changes (v1: the hand's axes by default)
RENDER_SIZE = (320, 240)  # width, height of render()'s image


def env_id(task_name: str, ablation_name: str) -> str:
    return f"cip_tamp/{task_name}-{ablation_name}-v{ENV_VERSION}"


def episode_horizon(task_name: str | Task, ablation_name: str) -> int:
    """Control steps before an episode is truncated: the task's horizon, twice that from home."""
    horizon = task(task_name).horizon
    return HOME_HORIZON_FACTOR * horizon if ablation(ablation_name).start == "home" else horizon


class CipEnv(gym.Env):
    # render_fps: one frame a control step
    metadata: ClassVar[dict] = {"render_modes": ["rgb_array"], "render_fps": WorldConfig.control_hz}

    def __init__(self, task_name: str | Task, ablation_name: str, start_mode: StartMode = "teleport",
                 reward_config: RewardConfig | None = None, learn_initiation: bool = True,
                 robot: str = "panda", ucb_c: float = 1.0, action_frame: ActionFrame = TRAINING_FRAME,
                 render_mode: str | None = None, observation: ObservationReading = BASE_READING) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not supported; use 'rgb_array' or None")
        self.render_mode = render_mode
        self.task, self.ablation = task(task_name), ablation(ablation_name)
        self.start_mode, self.learn_initiation = start_mode, learn_initiation
        self.reward_config = reward_config or RewardConfig()
        self.world = World.from_domain(self.task.domain, seed=0, robot=robot)
        cfg = load_control_config(robot)
        cfg = dataclasses.replace(cfg, safety=dataclasses.replace(cfg.safety, enabled=self.ablation.safety))
        self.reading = dataclasses.replace(cfg.action, frame=action_frame)  # how π's actions are read
        self.observation = observation  # and what it observes, in which frame
        self.loop = ControlLoop(self.world, cfg)
        self.profile = load_profile("default")
        self.initiation = GraspInitiationSet(object_grasps(self._handle_link(), self.task.grasp_pitches), ucb_c)
        home = self.ablation.start == "home"
        self.shaped = home or self.reward_config.grasp_start_shaping  # Φ ≡ 0 otherwise (see rewards)
        self.horizon = episode_horizon(task_name, ablation_name)
        never = self.horizon + 1  # e2e holds nothing at first: no contact-lost or stuck test
        self.failure = FailureConfig(timeout_steps=self.horizon,
                                     contact_lost_steps=never if home else FailureConfig.contact_lost_steps,
                                     stuck_steps=never if home else FailureConfig.stuck_steps)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (observation.dim,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (ACTION_DIM,), np.float32)
        self.grasp: StartGrasp | None = None
        self._bind_scene()

    # ---- scene -----------------------------------------------------------------------------------
    def _bind_scene(self) -> None:
        self.scene_object, self.part = self.world.scene.part(self.task.part)
        self.phase = PolicyPhase(self.loop, self.part.name, self.task.success_test, self.failure,
                                 self.reading, self.observation)

    def _handle_link(self) -> Link:
        obj, part = self.world.scene.part(self.task.part)
        return obj.articulation.link(part.handle_link)

    def handle_position(self) -> np.ndarray:
        return self.world.link_pose(self.scene_object.name, self.part.handle_link).translation

    def fraction(self) -> float:
        return self.phase.fraction()

    def held(self) -> bool:
        return self.phase.held()

    def planning_scene(self) -> PlanningScene:
        joints = {o.name: o.joint_positions() for o in self.world.objects.values()}
        return PlanningScene(self.loop.model, self.world.scene, self.profile.collision, joints)

    # ---- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        options = options or {}
        scene_seed = int(options.get("scene_seed", self.np_random.integers(2**31 - 1)))
        for _ in range(SCENE_DRAWS):
            try:
                self._reset_scene(scene_seed)
                break
            except NoReachableGrasp:  # outside every grasp's reach: not this skill's initiation set
                scene_seed = int(self.np_random.integers(2**31 - 1))
        else:
            raise NoReachableGrasp(f"no reachable grasp in {SCENE_DRAWS} scenes of '{self.task.domain}'")
        self.phase.reset()
        self._phi = self._potential()
        self._progress = progress(self.task.success_test, self.fraction())
        return self._observe(), {"scene_seed": scene_seed, "grasp": None if self.grasp is None else self.grasp.index}

    def _reset_scene(self, scene_seed: int) -> None:
        self.world.reset(seed=scene_seed)
        self._bind_scene()
        for name, value in self.task.setup:  # a range: drawn anew each reset, from the env's seeded RNG
            fraction = float(self.np_random.uniform(*value)) if isinstance(value, tuple) else value
            _, part = self.world.scene.part(name)
            self.world.set_object_joint(name, part.closed + fraction * (part.open - part.closed))
        self.loop.reset()
        self.grasp = None
        if self.ablation.start == "grasp":
            self._start_at_grasp(scene_seed)

    def _start_at_grasp(self, scene_seed: int) -> None:
        ps = self.planning_scene()
        X_WH = self.world.link_pose(self.scene_object.name, self.part.handle_link)
        allowed = frozenset({f"{self.scene_object.name}/{self.part.handle_link}"})
        if self.ablation.ucb and self.learn_initiation:
            def choose(available: list[int]) -> int:
                return self.initiation.select(available)
        elif self.ablation.ucb:
            def choose(available: list[int]) -> int:
                return self.initiation.ranked_by_success(available)[0]
        else:
            def choose(available: list[int]) -> int:
                return available[int(self.np_random.integers(len(available)))]
        self.grasp = choose_reachable(
            choose, lambda i: start_grasp(ps, self.profile, X_WH, allowed, self.ablation.ranked_ik, i,
                                          self.task.grasp_pitches),
            len(self.initiation.grasps))
        try:
            move_to_grasp(self.loop, self.start_mode, ps, self.profile, self.grasp, allowed, scene_seed)
        except MotionPlanningError as err:  # e.g. no head past an open drawer: this scene is outside I too
            raise NoReachableGrasp(f"no head to grasp {self.grasp.index}: {err}") from err
        for _ in range(GRASP_CLOSE_STEPS):
            self.loop.step(close_action())
        self.loop.safety.counters = SafetyCounters()  # count the policy's interventions only

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        verdict, fraction, held = self.phase.step(action)
        phi = self._potential(held)
        now = progress(self.task.success_test, fraction)
        r = reward(self.reward_config, self._progress, now, self._phi, phi, verdict.success)
        self._phi, self._progress = phi, now
        terminated = verdict.done and verdict.reason is not Reason.TIMEOUT
        truncated = verdict.reason is Reason.TIMEOUT
        if verdict.done and self.ablation.ucb and self.grasp is not None:
            self.initiation.record(self.grasp.index, verdict, evaluation=not self.learn_initiation)
        info = {"reason": verdict.reason.value, "detail": verdict.detail, "fraction": fraction,
                "success": verdict.success, "joint_limit": verdict.reason is Reason.JOINT_LIMIT,
                "interventions": self.loop.safety.counters.total}
        return self._observe(), float(r), bool(terminated), bool(truncated), info

    def render(self) -> np.ndarray | None:
        """The scene from the world's overview camera (``render_mode="rgb_array"``), else ``None``."""
        if self.render_mode is None:
            gym.logger.warn("render() without a render_mode returns nothing; make the env with "
                            "render_mode='rgb_array'")
            return None
        return self.world.render(overview_camera(self.world, *RENDER_SIZE)).rgb

    def close(self) -> None:
        self.world.close()

    # ---- observation -----------------------------------------------------------------------------
    def _potential(self, held: bool | None = None) -> float:
        if not self.shaped:
            return 0.0
        held = self.held() if held is None else held
        X_WT = self.world.proprioception().X_WT
        return potential(self.reward_config, float(np.linalg.norm(self.handle_position() - X_WT.translation)), held)

    def _observe(self) -> np.ndarray:
        return self.phase.observe()


def register_envs() -> list[str]:
    """Register every task × ablation under ``cip_tamp/<task>-<ablation>-v1``; returns the ids.

    Registered ``nondeterministic``: a seeded reset repeats exactly after the same history (the trainer
    rebuilds the env at each checkpoint, so resumed runs match), but not after a reset into another
    scene -- reloaded bodies get new PyBullet ids and the contact solver's state differs slightly.
    """
    ids = []
    for t in TASKS:
        for a in ABLATIONS:
            eid = env_id(t, a)
            if eid not in gym.registry:
                gym.register(eid, entry_point=CipEnv, nondeterministic=True, max_episode_steps=episode_horizon(t, a),
                             kwargs={"task_name": t, "ablation_name": a})
            ids.append(eid)
    return ids
