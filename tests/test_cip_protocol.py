"""The CIP protocol is what the library, the planner and the executor use: a user's own CIP with just
``spec``, ``policy`` and ``initiation`` (an initiation set with just ``grasps``, ``success_rates`` and
``ranked_by_success``) is registered and its grasps ranked; a loaded skill is made runnable in ``cip``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from test_executor import _example

from cip_tamp.cip.grasps import ObjectGrasp
from cip_tamp.cip.initiation import GraspInitiationSet, Outcome, ranked_by_success
from cip_tamp.cip.mlp_policy import Actor, MlpPolicy
from cip_tamp.cip.runnable import runnable
from cip_tamp.cip.skill_file import load_skill, save_skill
from cip_tamp.cip.spec import SkillSpec
from cip_tamp.learning.grasps import object_grasps
from cip_tamp.tamp import SkillLibrary, load_planning_domain
from cip_tamp.tamp.executor import Executor
from cip_tamp.tamp.grasp_choice import ranked_grasps
from cip_tamp.tamp.skill_attempt import SkillNotExecutable
from cip_tamp.tamp.skill_attempt import executable as _bound
from cip_tamp.world import World


def _drawer_spec() -> SkillSpec:
    """The spec of ``examples/scripted_skill.py``: a user's skill."""
    return _example("scripted_skill").scripted_open_drawer().spec


@dataclass
class UserInitiation:
    """Only the members the protocol declares; prefers the grasps in ``order``."""

    grasps: list[ObjectGrasp]
    order: list[int]

    def success_rates(self) -> np.ndarray:
        return np.linspace(0.9, 0.1, len(self.grasps))

    def ranked_by_success(self, available):
        return [i for i in self.order if i in available]


@dataclass
class UserCip:
    spec: SkillSpec
    policy: object
    initiation: UserInitiation | None = None


def test_a_user_cip_needs_only_spec_policy_and_initiation():
    skill = UserCip(_drawer_spec(), policy=lambda observation: np.zeros(13))
    assert SkillLibrary([skill]).get(skill.spec.name) is skill
    assert runnable(skill) is skill  # nothing to bind: a user's CIP runs as it is


def test_a_user_cip_without_a_policy_is_refused_by_name():
    with pytest.raises(SkillNotExecutable, match="pull_drawer_scripted.*no policy to run"):
        _bound(UserCip(_drawer_spec(), policy=None))


def test_the_executor_ranks_a_user_initiation_set_by_its_own_ranking():
    with World.from_domain("kitchen", seed=0) as world:
        world.set_object_joint("door1", 1.6)
        obj, part = world.scene.part("drawer1")
        grasps = object_grasps(obj.articulation.link(part.handle_link), (0.0, 0.3))
        order = list(range(len(grasps)))[::-1]  # the user's own preference: last candidate first
        skill = UserCip(_drawer_spec(), lambda observation: np.zeros(13), UserInitiation(grasps, order))
        executor = Executor(world, SkillLibrary([skill]), load_planning_domain("kitchen"))
        executor._sync()
        ranked, _ = ranked_grasps(world, executor.planning_scene, skill, "drawer1", set())
    assert len(ranked) >= 2, "too few reachable grasps among the skill's own candidates to rank"
    indices = [c.grasp.index for c in ranked]
    assert indices == [i for i in order if i in indices]
    rates = skill.initiation.success_rates()
    assert [c.score for c in ranked] == pytest.approx([rates[i] for i in indices])


def test_a_loaded_skill_is_made_runnable_with_its_mlp_and_initiation_set(tmp_path):
    spec = _drawer_spec()
    actor = Actor(spec.observation.dim, spec.action.dim, (8, 8))
    grasps = [ObjectGrasp.from_dict({"position": [0, 0, z], "rotation": np.eye(3).tolist(), "width": 0.02})
              for z in (0.0, 0.1, 0.2)]
    outcomes = [Outcome(1, True, "success"), Outcome(2, False, "stuck"), Outcome(1, True, "success")]
    saved = GraspInitiationSet(grasps, outcomes=outcomes)
    spec = SkillSpec(**{**spec.__dict__, "components": {"policy": {"kind": "mlp", "hidden": [8, 8]}}})
    save_skill(tmp_path / "skill", spec, actor.state_dict(), saved.to_dict())
    loaded = load_skill(tmp_path / "skill")
    assert loaded.policy is None and loaded.initiation is None  # planning reads the files, runs nothing
    skill = runnable(loaded)
    assert isinstance(skill.policy, MlpPolicy) and skill.policy(np.zeros(spec.observation.dim)).shape == (13,)
    wins, tries = saved.bandit.successes, saved.bandit.tries
    assert skill.initiation.ranked_by_success([0, 1, 2]) == ranked_by_success(wins, tries, [0, 1, 2]) == [1, 0, 2]
    assert skill.initiation.success_rates() == pytest.approx(saved.success_rates())
