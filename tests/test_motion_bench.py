"""The motion benchmark's quick run: every figure present, the queries solved (timings not asserted); its
multi-cabinet part on one scene of two cabinets."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from cip_tamp.cli.bench import load


@pytest.mark.slow  # about 25 s: 14 kitchen queries, one multi-cabinet scene, both compared with pybullet-planning
@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # pybullet-planning imports scipy.spatial.kdtree
def test_motion_benchmark_quick_run():
    figures = load("motion").run(quick=True)
    for key in ("queries", "success_rate", "median_ms", "p95_ms", "collision_checks_per_s",
                "pybullet_planning_median_ms", "pybullet_planning_ratio"):
        assert key in figures
    assert figures["queries"] == 14 and figures["success_rate"] >= 0.9, figures
    assert figures["collision_checks_per_s"] > figures["fcl_single_checks_per_s"]
    if figures["pybullet_planning_median_ms"] is None:
        assert figures["pybullet_planning_reason"]
    multi = figures["multi_cabinet"]
    # one scene, two cabinets: a head and a retreat per door and drawer, then the transit home
    assert multi["queries"] == 9 and multi["by_family"]["kitchen_side_by_side"]["queries"] == 9, multi
    assert [multi["by_kind"][k]["queries"] for k in ("head", "retreat", "home")] == [4, 4, 1]
    # 3 of the 4 heads plan in this scene today; which IK branch a goal lands on depends on the restarts' seeds
    # (adding skills to the library moved one head's goal into collision), so the figure is bounded, not pinned
    assert multi["by_kind"]["head"]["success_rate"] >= 0.75 and sum(multi["failures"].values()) < 9, multi
    for key in ("success_rate", "median_ms", "p95_ms", "failures", "retreats_from_a_slipped_grasp",
                "transit_median_ms", "pybullet_planning_median_ms", "pybullet_planning_ratio"):
        assert key in multi
    straight, transits = map(int, multi["transits_straight_line"].split("/"))
    assert transits == 5 - sum(multi["by_kind"]["home"]["failures"].values()) and 0 <= straight <= transits
    if multi["pybullet_planning_median_ms"] is None:
        assert multi["pybullet_planning_reason"]
    else:
        assert multi["pybullet_planning_queries"] == transits


@pytest.fixture(scope="module")
def two_right():
    """kitchen_two_right scene 0 walked (about 5 s: four skills), and where it left the parts."""
    chains = load("_motion_chains")
    robot = chains.RobotModel(chains.load_robot_spec("panda"))
    chain = chains.walk("kitchen_two_right", 0, chains.SkillLibrary.load(chains.data_dir("skills")), robot)
    return chains, chain, dict(chain.positions)


@pytest.mark.slow  # the two_right fixture
def test_the_chains_release_where_the_arm_under_control_could_have_let_go(two_right):
    """kitchen_two_right scene 0: following door1's swing with unconstrained IK put the forearm through
    cabinet2's open door and joint 2 within 0.04 rad of its limit -- releases π cannot reach under σ
    (its restoring torque holds a joint σ2 from its limit; the arm does not pass through a door), so the
    retreats from them measured nothing real. Each release is free of all but the part it held, σ2 in."""
    chains, chain, _ = two_right
    robot = chain.ps.robot
    retreats = [q for q in chain.queries if q.kind == "retreat" and q.release is not None]
    assert len(retreats) == 4
    for query in retreats:
        obj, pt = chain.scene.part(query.part)
        q, positions = query.release
        for part, value in positions.items():
            chain.move(part, value)
        assert not chain.ps.colliding_pairs(q, frozenset({f"{obj.name}/{pt.handle_link}", f"{obj.name}/{pt.link}"}))
        assert np.all(q >= robot.lower + chains.SIGMA2 - 1e-9) and np.all(q <= robot.upper - chains.SIGMA2 + 1e-9)


@pytest.mark.slow  # the two_right fixture
def test_a_slipped_grasp_is_released_where_the_arm_left_the_part(two_right):
    """kitchen_two_right scene 0: both doors' swings leave the arm's reach under σ part-way. The door goes
    no further than the hand takes it (a held door follows the hand, it is not swung through it), so π
    lets go with the fingers still round the handle; the retreat starts there. The executor's next
    grasp then takes the door on to its stop, from home."""
    _, chain, stops = two_right
    robot = chain.ps.robot
    slipped = [q for q in chain.queries if q.kind == "retreat" and q.followed is False]
    assert len(slipped) == 2 and all(stops[q.part] > 1.5 for q in slipped)  # at their stops after
    for query in slipped:
        q, positions = query.release
        for part, value in positions.items():
            chain.move(part, value)
        obj, pt = chain.scene.part(query.part)
        X_WH = chain.ps.link_pose(obj.name, pt.handle_link)
        offset = X_WH.actInv(robot.forward_kinematics(q).translation)  # the TCP in the handle's frame, bar along z
        assert np.linalg.norm(offset[:2]) < 0.005  # on the bar: still held


@pytest.mark.slow  # about 8 s: one scene of three cabinets walked
def test_the_chains_ask_the_steps_in_the_executors_order():
    """kitchen_three scene 0: the task planner opens door2 before door1, whose grasps the opened door2
    then blocks; the executor reorders the steps (PlanGeometry.ordered) so door1 goes first. The motions
    measured are the ones the executor asks, in its order."""
    chains = load("_motion_chains")
    robot = chains.RobotModel(chains.load_robot_spec("panda"))
    chain = chains.walk("kitchen_three", 0, chains.SkillLibrary.load(chains.data_dir("skills")), robot)
    heads = [q.part for q in chain.queries if q.kind == "head"]
    assert heads.index("door1") < heads.index("door2"), heads


@pytest.mark.slow  # about 3 s: one scene's plan walked, four skills
def test_every_head_of_a_chain_starts_free():
    """kitchen_side_by_side scene 3: door2's swing leaves the arm's reach; the executor takes it on to its
    stop and parks beside it. The drawer's head after it was sent from where the arm parked before the
    door swung on -- through the door: a start in collision, every grasp refused (GoalInCollision first)."""
    chains = load("_motion_chains")
    robot = chains.RobotModel(chains.load_robot_spec("panda"))
    chain = chains.walk("kitchen_side_by_side", 3, chains.SkillLibrary.load(chains.data_dir("skills")), robot)
    assert [q.failure for q in chain.queries if q.kind == "head" and q.failure] == []
    assert not any("StartInCollision" in q.detail or "start configuration" in q.detail for q in chain.queries)


@pytest.mark.slow  # about 20 s: one kitchen_stacked scene walked, pybullet-planning on its transits
def test_bench_motion_families_runs_only_those_multi_cabinet_queries():
    """``cip-tamp bench motion --families a,b``: only those families' chains (the kitchen's queries skipped);
    a name that is not a multi-cabinet family is refused in one line, exit 2, before any work."""
    cli = [sys.executable, "-m", "cip_tamp.cli.main", "bench", "motion", "--json", "--quick"]
    done = subprocess.run([*cli, "--families", "kitchen_stacked"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    figures = json.loads(done.stdout)
    assert list(figures) == ["multi_cabinet"] and list(figures["multi_cabinet"]["by_family"]) == ["kitchen_stacked"]
    bad = subprocess.run([*cli, "--families", "kitchen"], capture_output=True, text=True, check=False)
    assert bad.returncode == 2 and bad.stderr.strip().count("\n") == 0 and "multi-cabinet family" in bad.stderr
