"""Fixtures several test files share, defined once: the Panda's model and the kitchen as each layer sees it.

Module-scoped like the per-file fixtures they replace: each test file builds its own, so no state leaks
between files. The kitchen fixtures are named by what they are (a planning scene, a planning domain, a
simulated world), since each file's ``kitchen`` meant a different one. Imports are inside the fixtures:
this file is loaded for every test run, and a file that needs none of them should not pay for pinocchio,
PyBullet and the planner.

No test reads or writes the real per-user skill library (``~/.local/share/cip-tamp/skills``): every test
gets a fresh, not yet created one in its tmp folder through ``CIP_TAMP_SKILLS``, which the ``cip-tamp``
processes tests start inherit; a session-wide one covers module-scoped fixtures, set up before it.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from cip_tamp.motion import PlanningScene
    from cip_tamp.robot import RobotModel
    from cip_tamp.tamp import PlanningDomain
    from cip_tamp.world import World


@pytest.fixture(scope="session", autouse=True)
def _no_real_user_skills(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("CIP_TAMP_SKILLS", str(tmp_path_factory.mktemp("session_user") / "skills"))
        yield


@pytest.fixture(autouse=True)
def user_skills(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> Path:
    """This test's own user skill library (``CIP_TAMP_SKILLS``), not created: a user who never registered."""
    folder = tmp_path_factory.mktemp("user") / "skills"
    monkeypatch.setenv("CIP_TAMP_SKILLS", str(folder))
    return folder


@pytest.fixture(scope="module")
def panda() -> RobotModel:
    from cip_tamp.robot import RobotModel, load_robot_spec

    return RobotModel(load_robot_spec("panda"))


@pytest.fixture(scope="module")
def kitchen_scene(panda: RobotModel) -> PlanningScene:
    """The kitchen's scene 0 for collision checking and motion planning (no simulator)."""
    from cip_tamp.motion import PlanningScene
    from cip_tamp.scene import load_domain

    return PlanningScene(panda, load_domain("kitchen").sample_scene(0))


@pytest.fixture(scope="module")
def kitchen_domain() -> PlanningDomain:
    """The kitchen's symbolic planning domain (types, predicates, grounding rules)."""
    from cip_tamp.tamp import load_planning_domain

    return load_planning_domain("kitchen")


@pytest.fixture(scope="module")
def kitchen_world() -> Iterator[World]:
    """The kitchen simulated in PyBullet (scene seed 1)."""
    from cip_tamp.world import World

    with World.from_domain("kitchen", seed=1) as world:
        yield world
