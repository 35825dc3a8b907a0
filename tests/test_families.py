"""The composition families (docs/scenes.md): sound scenes, the planned goal of each, runs that pass today,
and ``cip-tamp bench composition``'s output."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from cip_tamp.cli.bench import load as load_benchmark
from cip_tamp.cli.goal_args import plan_in_reset_scene
from cip_tamp.scene import available_domains, load_domain, load_planning_domain
from cip_tamp.scene.clearance import clashes
from cip_tamp.tamp.goals import parse_goal
from cip_tamp.tamp.library import SkillLibrary

FAMILIES = load_benchmark("composition").FAMILIES
NEW = [name for name in FAMILIES if name != "kitchen"]
SEEDS = (0, 1, 2)


# Families whose goal the shipped skills reach today (docs/scenes.md's table), with a scene they pass in;
# kitchen_resized's run is the JSON test's and kitchen_wide's the Ctrl-C test's (one process each).
# kitchen_mirrored passes since the shipped open_door reads the part frame (mirrored for a left hinge);
# kitchen_two_right, kitchen_stacked and kitchen_three compose too (seed 0) but each run costs 20-40 s, so their
# reach is tested in tests/test_travel_reach.py.
PASSING_TODAY = {"kitchen_side_by_side": 0, "kitchen_mirrored": 0}


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *args], capture_output=True, text=True,
                          timeout=300, check=False)


def test_every_family_is_a_domain_with_the_kitchens_planning_domain():
    assert set(FAMILIES) <= set(available_domains())
    kitchen = load_planning_domain("kitchen")
    for name in NEW:
        planning = load_planning_domain(name)
        assert (planning.types, planning.predicates) == (kitchen.types, kitchen.predicates), name


@pytest.mark.parametrize("name", NEW)
def test_family_scenes_are_deterministic_and_keep_their_cabinets_apart(name):
    domain = load_domain(name)
    a, b = domain.sample_scene(SEEDS[0]), domain.sample_scene(SEEDS[0])
    assert [o.X_WO for o in a.objects] == [o.X_WO for o in b.objects]
    for seed in SEEDS:
        assert clashes(domain.sample_scene(seed)) == [], name


def test_clashes_names_cabinets_drawn_into_each_other(tmp_path):
    """Side by side 0.335 m apart: 5 mm between the carcasses, closer than the 1 cm margin."""
    data = yaml.safe_load(Path(load_domain("kitchen_side_by_side").source).read_text())
    data["objects"][0]["pose"] = {"x": 0.64, "y": -0.1675, "z": 0.3}
    data["objects"][1]["pose"] = {"x": 0.64, "y": 0.1675, "z": 0.3}
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    found = clashes(load_domain(path).sample_scene(0))
    assert len(found) == 1 and "cabinet1 and cabinet2 come within 1 cm" in found[0], found


def _steps(name: str) -> list[str]:
    return [str(s) for s in plan_in_reset_scene(name, parse_goal(FAMILIES[name]), SkillLibrary.load(), 0).steps]


@pytest.mark.parametrize("name", FAMILIES)
def test_the_planner_opens_every_drawer_of_a_family_after_its_own_door(name):
    cabinets = len(load_domain(name).objects)
    steps = _steps(name)
    assert 2 <= len(steps) <= 6
    assert sorted(steps) == sorted([f"open_door door{k}" for k in range(1, cabinets + 1)]
                                   + [f"open_drawer drawer{k}" for k in range(1, cabinets + 1)]), steps
    for k in range(1, cabinets + 1):
        assert steps.index(f"open_door door{k}") < steps.index(f"open_drawer drawer{k}"), steps


@pytest.mark.slow
@pytest.mark.parametrize("name", PASSING_TODAY)
def test_a_family_that_composes_today_runs_to_its_goal(name, tmp_path):
    done = _cli("run", "--domain", name, "--goal", FAMILIES[name], "--seed", str(PASSING_TODAY[name]),
                "--out", str(tmp_path))
    report = json.loads((tmp_path / "report.json").read_text())
    assert done.returncode == 0 and report["success"], (done.stderr[-2000:], report["failure"])
    assert [s["action"] for s in report["steps"]] == report["plan"]  # each step ran once, no replan
    assert sorted(report["plan"]) == sorted(_steps(name))  # the planner's steps, maybe reordered (step_order.py)


def test_a_second_cabinets_door_blocks_and_is_obstructed_by_only_its_own_drawer():
    """Grounded per cabinet: ``blocks`` from each cabinet's own door and drawer, ``obstructs`` from the
    shapes (every part open: each drawer sticks out into its own door's way only, not the neighbour's)."""
    from cip_tamp.tamp.grounding import ground
    from cip_tamp.tamp.scene_view import SceneView

    domain = load_domain("kitchen_side_by_side")
    scene, planning = domain.sample_scene(0), load_planning_domain("kitchen_side_by_side")
    closed = ground(planning, SceneView(domain, scene))
    every_open = {name: part.open for name, (_, part) in scene.parts.items()}
    opened = ground(planning, SceneView(domain, scene, every_open))
    own = {("blocks", "door1", "drawer1"), ("blocks", "door2", "drawer2")}
    assert {f for f in closed.facts if f[0] in ("blocks", "obstructs")} == own
    assert {f for f in opened.facts if f[0] in ("blocks", "obstructs")} == own | {
        ("obstructs", "drawer1", "door1"), ("obstructs", "drawer2", "door2")}


def test_bench_composition_refuses_bad_options_in_one_line_before_any_scene():
    unknown = _cli("bench", "composition", "--families", "kitchen,kitchn")
    assert unknown.returncode == 2 and unknown.stdout == ""
    assert unknown.stderr.strip().splitlines() == [
        "cip-tamp bench: error: --families: unknown family 'kitchn'; known: " + ", ".join(FAMILIES)]
    other = _cli("bench", "planning", "--scenes", "3")
    assert other.returncode == 2 and "benchmark 'planning' takes no --scenes" in other.stderr
    assert len(other.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_bench_composition_json_is_one_object_per_family_with_the_issues_figures():
    done = _cli("bench", "composition", "--json", "--scenes", "1", "--families", "kitchen_resized")
    assert done.returncode == 0, done.stderr[-2000:]
    figures = json.loads(done.stdout)
    assert set(figures) == {"success_rate", "scenes", "families"} and figures["scenes"] == 1
    family = figures["families"]["kitchen_resized"]
    issue = {"success_rate", "scenes", "median_wall_s", "failures", "runs_with_unexpected_contacts"}
    assert issue <= set(family)
    assert family["scenes"] == 1 and family["per_scene"][0]["seed"] == 0
    assert figures["success_rate"] == family["success_rate"] == 1.0 and family["failures"] == {}
    assert family["median_wall_s"] > 0 and family["runs_with_unexpected_contacts"] in (0, 1)
    assert "composition: kitchen_resized scene 1/1 (seed 0): ok" in done.stderr


@pytest.mark.slow
def test_ctrl_c_prints_the_scenes_measured_so_far_and_exits_130():
    # A suite started as a background job (`make test &`) inherits SIGINT ignored, which a child keeps
    # across exec, and Python then installs no KeyboardInterrupt handler: the benchmark ran on to the end.
    # A handler here (not an ignore) becomes the default in the child, as in a terminal.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    bench = subprocess.Popen([sys.executable, "-m", "cip_tamp.cli.main", "bench", "composition", "--json",
                              "--scenes", "3", "--families", "kitchen_wide"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    first = bench.stderr.readline()
    while "scene 1/3" not in first:  # warnings of the imports may come first
        assert first, "the benchmark ended before its first scene"
        first = bench.stderr.readline()
    bench.send_signal(signal.SIGINT)
    out, err = bench.communicate(timeout=120)
    assert bench.returncode == 130, err
    figures = json.loads(out)
    wide = figures["families"]["kitchen_wide"]
    assert figures["interrupted"] is True and wide["scenes"] in (1, 2) and "interrupted" in err
    assert first.startswith("composition: kitchen_wide scene 1/3 (seed 0): ok")  # it composes today
    assert wide["per_scene"][0] == {**wide["per_scene"][0], "seed": 0, "success": True}


def _reached(model, X_WH) -> bool:
    """Some grasp of the handle has an IK solution: the approach turned about the bar by up to 1.2 rad,
    level or pitched 0.3 rad, either roll (the near ones first: they usually are the one)."""
    from cip_tamp.motion.approach import handle_grasp
    from cip_tamp.robot.ik import IKConfig, NoIKSolution, solve_ik

    config = IKConfig(restarts=8, solutions=1, max_iterations=300)
    for tilt in sorted(np.linspace(-1.2, 1.2, 9), key=abs):
        for pitch in (0.0, 0.3):
            for roll in (0.0, np.pi):
                try:
                    solve_ik(model, handle_grasp(X_WH, roll=roll, tilt=tilt, pitch=pitch), config=config)
                    return True
                except NoIKSolution:
                    continue
    return False


@pytest.mark.slow
@pytest.mark.parametrize("name", NEW)
def test_every_handle_of_a_family_is_within_the_pandas_reach(name):
    """Reachable in principle: every handle, closed and 80 % open (the success threshold), has a grasp
    with an IK solution in scene 0."""
    from cip_tamp.robot.model import RobotModel
    from cip_tamp.robot.spec import load_robot_spec

    model = RobotModel(load_robot_spec("panda"))
    for part_name, (obj, part) in load_domain(name).sample_scene(0).parts.items():
        for fraction in (0.0, 0.8):
            q = {part.joint: part.closed + fraction * (part.open - part.closed)}
            X_WH = obj.link_poses(q)[part.handle_link]
            assert _reached(model, X_WH), f"{name}: {part_name} at {fraction:.0%} open is out of reach"
