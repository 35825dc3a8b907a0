"""Predicates users declare in predicates.yaml: joint bands and relations read off the state (sweeps),
grounded from the scene's geometry, checked against PyBullet and planned with."""

from __future__ import annotations

import dataclasses
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from cip_tamp.action_config import ACTION_NAMES, ActionConfig
from cip_tamp.cip import spec_from_dict
from cip_tamp.cip.observation import OBSERVATION_NAMES
from cip_tamp.cip.scripted import HandleFollower, ScriptedSkill
from cip_tamp.errors import ConfigError
from cip_tamp.scene.domain import Domain, load_domain
from cip_tamp.schema import to_dict
from cip_tamp.tamp import TaskPlannerProfile, load_planning_domain, parse_goal, plan_task
from cip_tamp.tamp.grounding import ArticulatedObject, WorldSnapshot, ground
from cip_tamp.tamp.scene_view import SceneView
from cip_tamp.world import World

DOOR_OPEN = math.radians(100.0)


@pytest.fixture(scope="module")
def kitchen():
    return load_planning_domain("kitchen"), load_domain("kitchen")


def facts(kitchen, door: float, drawer: float) -> set[tuple[str, ...]]:
    domain, scene_domain = kitchen
    view = SceneView(scene_domain, scene_domain.sample_scene(0), {"door1": door, "drawer1": drawer})
    return set(ground(domain, view).facts)


def test_ajar_is_a_band_between_open_and_closed(kitchen):
    travel = math.radians(105.0)
    assert ("ajar", "door1") in facts(kitchen, 0.4 * travel, 0.0)
    assert ("ajar", "door1") not in facts(kitchen, 0.1 * travel, 0.0)
    assert ("ajar", "door1") not in facts(kitchen, 0.7 * travel, 0.0)
    assert ("ajar", "drawer1") in facts(kitchen, DOOR_OPEN, 0.1)  # 0.4 of the drawer's 0.25 m


def test_obstructs_follows_the_drawer_not_the_scene(kitchen):
    assert ("obstructs", "drawer1", "door1") in facts(kitchen, DOOR_OPEN, 0.25)
    assert ("obstructs", "drawer1", "door1") in facts(kitchen, DOOR_OPEN, 0.05)
    closed = facts(kitchen, DOOR_OPEN, 0.0)
    assert ("obstructs", "drawer1", "door1") not in closed and ("blocks", "door1", "drawer1") in closed
    # a drawer within its 'closed' band never keeps the door from 'closed'
    assert ("obstructs", "drawer1", "door1") not in facts(kitchen, DOOR_OPEN, 0.05 * 0.25)


def test_a_snapshot_states_where_parts_stop(kitchen):
    """A state estimate without a scene (a real robot's) gives the stops; unstated ones stop nothing."""
    domain, _ = kitchen
    objects = {"door1": ArticulatedObject("door", DOOR_OPEN, 0.0, math.radians(105.0)),
               "drawer1": ArticulatedObject("drawer", 0.25, 0.0, 0.25)}
    held = WorldSnapshot(objects, stops={("door1", "drawer1", False): 0.7})
    assert ("obstructs", "drawer1", "door1") in ground(domain, held).facts
    assert ("obstructs", "drawer1", "door1") not in ground(domain, WorldSnapshot(objects)).facts


@pytest.mark.parametrize("field, value, problem", [
    ("moving", "x", "'x' is not a parameter of obstructs"),
    ("short_of", "blocks", "'blocks' is not a joint predicate"),
])
def test_a_bad_sweep_names_the_file_and_the_field(tmp_path, field, value, problem):
    folder = tmp_path / "kitchen"
    shutil.copytree(Path(load_domain("kitchen").source).parent, folder)
    path = folder / "predicates.yaml"
    declared = "obstructs: {sweep: {moving: d, short_of: closed}}"
    assert declared in path.read_text()
    sweep = {"moving": "d", "short_of": "closed", field: value}
    path.write_text(path.read_text().replace(declared, f"obstructs: {{sweep: {sweep}}}".replace("'", "")))
    with pytest.raises(ConfigError, match=f"{path}.*obstructs.sweep.{field}.*{problem}"):
        load_planning_domain(folder)


def push(world: World, name: str, force: float, seconds: float, opening: bool) -> None:
    """A steady push on a part's handle along the way it opens or closes (recomputed as the part moves)."""
    obj, part = world.scene.part(name)
    step = 1e-3 * np.sign(part.open - part.closed) * (1.0 if opening else -1.0)
    for _ in range(int(seconds / world.dt)):
        q = world.object_joint_state(name)[0]
        here, ahead = (obj.link_poses({part.joint: a})[part.handle_link].translation for a in (q, q + step))
        direction = (ahead - here) / np.linalg.norm(ahead - here)
        world.apply_force(obj.name, part.handle_link, force * direction, here)
        world.step_physics(1)


def resized(scale: float) -> Domain:
    """The kitchen with the cabinet, door and drawer ``scale`` times as wide (issue #28's size ranges)."""
    domain = load_domain("kitchen")
    spec = domain.objects[0]
    c = spec.cabinet
    door = dataclasses.replace(c.door, width=c.door.width * scale)
    drawer = dataclasses.replace(c.drawer, width=c.drawer.width * scale)
    cabinet = dataclasses.replace(c, width=c.width * scale, door=door, drawer=drawer)
    return dataclasses.replace(domain, objects=(dataclasses.replace(spec, cabinet=cabinet),))


@pytest.mark.parametrize("scale", [1.0, 0.85, 1.15])
def test_pushed_door_stops_where_obstructs_says_and_closes_without_the_drawer(kitchen, scale):
    domain, _ = kitchen
    with World.from_domain(resized(scale), seed=0) as world:
        world.set_object_joint("drawer1", 0.25)
        world.set_object_joint("door1", DOOR_OPEN)
        view = SceneView.from_world(world)
        predicted = view.sweep_stop("door1", "drawer1", opening=False) * math.radians(105.0)
        assert ("obstructs", "drawer1", "door1") in ground(domain, view).facts
        push(world, "door1", 3.0, 2.0, opening=False)
        assert world.object_joint_state("door1")[0] == pytest.approx(predicted, abs=math.radians(1.0))
        assert math.degrees(predicted) > 60.0  # the drawer really holds the door open
        state = ground(domain, SceneView.from_world(world))
        assert ("obstructs", "drawer1", "door1") in state.facts and not state.holds("closed", "door1")

        world.reset()
        world.set_object_joint("door1", DOOR_OPEN)
        assert ("obstructs", "drawer1", "door1") not in ground(domain, SceneView.from_world(world)).facts
        push(world, "door1", 3.0, 2.0, opening=False)
        assert ground(domain, SceneView.from_world(world)).holds("closed", "door1")


def scripted(name: str, object_type: str, parameters: dict[str, str], precondition: list[str],
             add: list[str], delete: list[str], success: dict) -> ScriptedSkill:
    reading = ActionConfig()
    spec = spec_from_dict({
        "name": name, "version": 1, "object_type": object_type, "description": "test: scripted π",
        "pddl": {"parameters": parameters, "precondition": precondition, "add": add, "delete": delete},
        "success": {"object": "o", "joint": success},
        "observation": {"dim": len(OBSERVATION_NAMES), "names": list(OBSERVATION_NAMES)},
        "action": {"dim": len(ACTION_NAMES), "names": list(ACTION_NAMES), "config": to_dict(reading)},
        "components": {"policy": {"kind": "scripted", "class": "HandleFollower"}},
    })
    return ScriptedSkill(spec, HandleFollower(reading=reading))


CLOSE_SKILLS = (
    scripted("close_drawer_scripted", "drawer", {"o": "drawer", "d": "door"}, ["(not (closed ?o))"],
             ["(closed ?o)"], ["(open ?o)", "(obstructs ?o ?d)"], {"at_most": 0.05}),
    scripted("close_door_scripted", "door", {"o": "door"},
             ["(not (closed ?o))", "(forall (?x - drawer) (not (obstructs ?x ?o)))"],
             ["(closed ?o)"], ["(open ?o)"], {"at_most": 0.05}),
)


@pytest.mark.parametrize("engine", ["fast-downward", "pyperplan"])
def test_closing_the_door_past_an_open_drawer_plans_closing_the_drawer_first(kitchen, engine):
    domain, scene_domain = kitchen
    scene, profile = scene_domain.sample_scene(0), TaskPlannerProfile((engine,))
    goal = parse_goal("(closed door1)")
    drawer_out = SceneView(scene_domain, scene, {"door1": DOOR_OPEN, "drawer1": 0.25})
    assert [str(s) for s in plan_task(domain, CLOSE_SKILLS, drawer_out, goal, profile).steps] == [
        "close_drawer_scripted drawer1 door1", "close_door_scripted door1"]
    drawer_in = SceneView(scene_domain, scene, {"door1": DOOR_OPEN, "drawer1": 0.0})
    assert [str(s) for s in plan_task(domain, CLOSE_SKILLS, drawer_in, goal, profile).steps] == [
        "close_door_scripted door1"]


@pytest.fixture(scope="module")
def holds_shut(tmp_path_factory):
    """The kitchen plus the reverse relation, read off the state: the door, where it is now, keeps the
    drawer from reaching 'open'."""
    folder = tmp_path_factory.mktemp("domain") / "kitchen"
    shutil.copytree(Path(load_domain("kitchen").source).parent, folder)
    pddl = folder / "domain.pddl"
    pddl.write_text(pddl.read_text().replace("- door))", "- door)\n    (holds_shut ?d - door ?o - drawer))"))
    with (folder / "predicates.yaml").open("a") as f:
        f.write("holds_shut: {sweep: {moving: o, short_of: open}}\n")
    return load_planning_domain(folder)


def test_a_sweep_towards_open_is_the_door_holding_the_drawer_in(holds_shut):
    scene_domain = load_domain("kitchen")
    scene = scene_domain.sample_scene(0)
    state = {deg: ground(holds_shut, SceneView(scene_domain, scene, {"door1": math.radians(deg)}))
             for deg in (0.0, 45.0, 90.0)}
    held = [state[deg].holds("holds_shut", "door1", "drawer1") for deg in (0.0, 45.0, 90.0)]
    assert held == [True, True, False]


@pytest.mark.parametrize("scale", [1.0, 1.15])
def test_a_pulled_drawer_stops_at_the_closed_door_where_the_sweep_says(scale):
    with World.from_domain(resized(scale), seed=0) as world:
        predicted = SceneView.from_world(world).sweep_stop("drawer1", "door1", opening=True) * 0.25
        push(world, "drawer1", 20.0, 1.0, opening=True)
        assert world.object_joint_state("drawer1")[0] == pytest.approx(predicted, abs=0.002)
        assert predicted < 0.01  # the 7 mm gap behind the closed door

        world.reset()
        world.set_object_joint("door1", DOOR_OPEN)
        assert SceneView.from_world(world).sweep_stop("drawer1", "door1", opening=True) == 1.0
        push(world, "drawer1", 20.0, 1.0, opening=True)
        assert world.object_joint_state("drawer1")[0] > 0.8 * 0.25


def test_a_sweep_short_of_a_middle_band_is_refused(tmp_path):
    folder = tmp_path / "kitchen"
    shutil.copytree(Path(load_domain("kitchen").source).parent, folder)
    path = folder / "predicates.yaml"
    path.write_text(path.read_text().replace("short_of: closed", "short_of: ajar"))
    with pytest.raises(ConfigError, match="obstructs.sweep.short_of.*'ajar'.*must hold at exactly one end"):
        load_planning_domain(folder)


def test_two_cabinets_side_by_side_relate_only_their_own_parts(kitchen):
    domain, scene_domain = kitchen
    first = scene_domain.objects[0]
    c = first.cabinet
    cabinet = dataclasses.replace(c, door=dataclasses.replace(c.door, name="door2"),
                                  drawer=dataclasses.replace(c.drawer, name="drawer2"))
    beside = dataclasses.replace(first.pose, y=0.45)
    second = dataclasses.replace(first, name="cabinet2", pose=beside, cabinet=cabinet)
    both = dataclasses.replace(scene_domain, objects=(first, second))
    view = SceneView(both, both.sample_scene(0), {"door1": DOOR_OPEN, "door2": DOOR_OPEN, "drawer1": 0.25})
    related = {f for f in ground(domain, view).facts if f[0] == "obstructs"}
    assert related == {("obstructs", "drawer1", "door1")}


def test_a_band_tightened_by_the_release_margin_moves_each_bound_inwards():
    from cip_tamp.scene.conditions import JointFraction

    def bounds(test: JointFraction) -> tuple:
        return test.at_least, test.at_most

    assert bounds(JointFraction(at_least=0.8).tightened(0.06)) == (pytest.approx(0.86), None)  # further open
    assert bounds(JointFraction(at_most=0.05).tightened(0.06)) == (None, 0.0)  # closed: to the end
    assert bounds(JointFraction(0.2, 0.6).tightened(0.06)) == (pytest.approx(0.26), pytest.approx(0.54))
    assert bounds(JointFraction(0.4, 0.45).tightened(0.06)) == (pytest.approx(0.425),) * 2  # too narrow: middle
