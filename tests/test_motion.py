"""Motion layer without the simulator: disabled pairs, profiles, the planner, timing, sync, failures."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from cip_tamp.control import load_control_config
from cip_tamp.errors import ConfigError
from cip_tamp.motion import (
    GoalInCollision,
    GoalUnreachable,
    OutsideJointLimits,
    PlannerProfile,
    PlanningScene,
    PlanningTimeout,
    StartInCollision,
    disabled_pairs,
    handle_grasp,
    load_profile,
    plan_head,
    plan_joint_path,
    time_parameterize,
)
from cip_tamp.motion.resolution import bisection_order, motion_steps
from cip_tamp.robot import IKConfig, solve_ik
from cip_tamp.scene import Articulation, Box, Link, Scene, SceneObject, Shape, load_domain, pose
from cip_tamp.schema import from_dict

FAST = PlannerProfile(time_limit=0.3)
MARGIN = PlannerProfile().joint_limit_margin


def _boxes(name: str, boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]]) -> SceneObject:
    """A static object made of boxes (size, centre in the world): a scene built for one test."""
    link = Link(name, tuple(Shape(Box(s), pose(c)) for s, c in boxes), 1.0)
    return SceneObject(name, Articulation(name, (link,), ()), pin.SE3.Identity())


def test_disabled_pairs_are_sampled_and_cover_the_hand_written_list(panda):
    pairs = disabled_pairs(panda)
    assert ("panda_hand", "panda_link7") in pairs.adjacent
    assert ("panda_leftfinger", "panda_rightfinger") in pairs.default
    for a, b in panda.spec.disabled_collision_links:
        assert tuple(sorted((a, b))) in pairs.all
    # pairs that really meet stay checked: the hand can hit the base
    assert ("panda_hand", "panda_link0") not in pairs.all


def test_profile_loads_and_rejects_typos():
    profile = load_profile("default")
    assert profile.algorithm == "RRTConnect" and profile.collision.backend == "coal"
    assert load_profile("optimizing").algorithm == "BITstar"
    with pytest.raises(ConfigError, match="algoritm"):
        from_dict(PlannerProfile, {"algoritm": "RRT"})
    with pytest.raises(ConfigError, match="algorithm"):
        from_dict(PlannerProfile, {"algorithm": "Dijkstra"})


def test_resolution_bounds_cartesian_motion(panda, kitchen_scene):
    assert sorted(bisection_order(9) * 9) == pytest.approx(range(1, 10))
    rng = np.random.default_rng(3)
    for _ in range(20):
        q1, q2 = panda.random_configuration(rng, MARGIN), panda.random_configuration(rng, MARGIN)
        n = motion_steps(q1, q2, kitchen_scene.lever_arms, 0.005)
        a, b = (panda.forward_kinematics(q1 + (q2 - q1) * s, "panda_hand").translation for s in (0.0, 1.0 / n))
        assert np.linalg.norm(b - a) <= 0.005


def test_planned_paths_are_free_when_rechecked_densely(panda, kitchen_scene):
    rng = np.random.default_rng(5)
    free = [q for q in (panda.random_configuration(rng, MARGIN) for _ in range(60))
            if kitchen_scene.is_free(q)]
    for k in range(4):
        path = plan_joint_path(kitchen_scene, free[2 * k], free[2 * k + 1], PlannerProfile(try_direct=False), seed=k)
        for q1, q2 in zip(path.waypoints[:-1], path.waypoints[1:]):
            for s in np.linspace(0, 1, 400):  # far finer than the planner's own checks
                assert kitchen_scene.is_free(q1 + s * (q2 - q1))


def test_same_seed_same_path(panda, kitchen_scene):
    rng = np.random.default_rng(7)
    a, b = [q for q in (panda.random_configuration(rng, MARGIN) for _ in range(20))
            if kitchen_scene.is_free(q)][:2]
    profile = PlannerProfile(try_direct=False)
    p1, p2 = (plan_joint_path(kitchen_scene, a, b, profile, seed=11) for _ in range(2))
    assert p1.waypoints.shape == p2.waypoints.shape and np.allclose(p1.waypoints, p2.waypoints)


@pytest.mark.parametrize("algorithm", ["RRTConnect", "PRM", "BITstar"])
def test_algorithms_from_the_profile(panda, kitchen_scene, algorithm):
    home = np.array(panda.spec.home)
    goal = home + np.array([1.2, 0.3, 0.0, 0.3, 0.0, 0.0, 0.0])
    path = plan_joint_path(kitchen_scene, home, goal, PlannerProfile(algorithm=algorithm, try_direct=False, time_limit=0.5))
    assert np.allclose(path.waypoints[0], home) and np.allclose(path.waypoints[-1], goal)


def test_timing_respects_limits(panda):
    limits = panda.spec.limits
    v, a = np.asarray(limits.velocity), np.asarray(limits.acceleration)
    rng = np.random.default_rng(2)
    waypoints = np.array([panda.random_configuration(rng, MARGIN) for _ in range(4)])
    traj = time_parameterize(waypoints, v, a)
    samples = [traj.sample(t) for t in np.linspace(0, traj.duration, 3000)]
    assert np.all(np.abs([s[1] for s in samples]) <= v + 1e-9)
    assert np.all(np.abs([s[2] for s in samples]) <= a + 1e-9)
    assert np.allclose(traj.sample(traj.duration)[0], waypoints[-1])
    for w in waypoints[1:-1]:  # passes through (and rests at) every waypoint
        assert min(np.max(np.abs(s[0] - w)) for s in samples) < 1e-2


def test_sync_moves_the_door_in_the_planning_scene(panda):
    scene = load_domain("kitchen").sample_scene(0)
    ps = PlanningScene(panda, scene)
    door = next(o for o in ps.obstacles if o.owner == "cabinet1/door1")
    # the hand pushed into the closed door's panel, approaching it head on
    X_WG = pin.SE3(np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]), door.X_WS.translation)
    q = solve_ik(panda, X_WG, np.array(panda.spec.home), config=IKConfig(seed=1))[0].q
    assert "cabinet1/door1" in {ps.owner(b) for _, b in ps.checker.colliding_pairs(q)}
    rng = np.random.default_rng(0)
    Q = np.array([panda.random_configuration(rng, MARGIN) for _ in range(300)])
    closed = [ps.checker.in_collision(x) for x in Q]
    ps.sync({"cabinet1": {"door1_hinge": 1.4}})
    assert ps.joint_positions["cabinet1"]["door1_hinge"] == 1.4
    fresh = PlanningScene(panda, scene, joint_positions={"cabinet1": {"door1_hinge": 1.4}})
    synced = [ps.checker.in_collision(x) for x in Q]
    assert synced == [fresh.checker.in_collision(x) for x in Q]  # synced = built at that state
    moved = next(o for o in ps.obstacles if o.name == door.name)
    assert synced != closed and not moved.X_WS.isApprox(door.X_WS, 1e-6)
    ps.sync({"cabinet1": {"door1_hinge": 0.0}})
    assert [ps.checker.in_collision(x) for x in Q] == closed
    with pytest.raises(KeyError, match="door1_hinge"):
        ps.sync({"cabinet1": {"door_hinge": 1.0}})


def test_start_in_collision_fails_at_once(panda):
    home = np.array(panda.spec.home)
    hand = panda.forward_kinematics(home, "panda_hand").translation
    ps = PlanningScene(panda, Scene("test", 0, (_boxes("block", [((0.1, 0.1, 0.1), tuple(hand))]),)))
    with pytest.raises(StartInCollision) as err:
        plan_joint_path(ps, home, home + 0.3, FAST, seed=4)
    ev = err.value.evidence
    assert ev.check == "start" and ev.seed == 4 and ev.status == "not run" and ev.elapsed_s < 0.05
    assert any("block" in b for _, b in ev.colliding_pairs)


def test_goal_in_collision_fails_at_once(panda):
    home = np.array(panda.spec.home)
    goal = home + np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    hand = panda.forward_kinematics(goal, "panda_hand").translation
    ps = PlanningScene(panda, Scene("test", 0, (_boxes("block", [((0.1, 0.1, 0.1), tuple(hand))]),)))
    with pytest.raises(GoalInCollision) as err:
        plan_joint_path(ps, home, goal, PlannerProfile(time_limit=5.0))
    assert err.value.evidence.check == "goal" and err.value.evidence.elapsed_s < 0.05


def test_blocked_query_times_out(panda):
    home = np.array(panda.spec.home)
    goal = home + np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    a, b = (panda.forward_kinematics(q, "panda_hand").translation for q in (home, goal))
    mid = (a + b) / 2
    mid[:2] *= np.linalg.norm(a[:2]) / np.linalg.norm(mid[:2])  # on the hand's arc: a block across its swing,
    ps = PlanningScene(panda, Scene("test", 0, (_boxes("block", [((0.12, 0.12, 0.25), tuple(mid))]),)))  # no time
    assert ps.is_free(goal) and ps.is_free(home)
    with pytest.raises(PlanningTimeout) as err:
        plan_joint_path(ps, home, goal, PlannerProfile(time_limit=0.002), seed=1)
    ev = err.value.evidence
    assert ev.check == "planner" and ev.elapsed_s >= 0.002 and ev.status in ("Timeout", "Approximate solution")


def test_goal_near_a_joint_limit_is_refused(panda, kitchen_scene):
    home = np.array(panda.spec.home)
    goal = home.copy()
    goal[0] = panda.upper[0] - MARGIN / 2
    with pytest.raises(OutsideJointLimits) as err:
        plan_joint_path(kitchen_scene, home, goal, FAST)
    assert err.value.evidence.check == "goal limits"


def test_unreachable_goal_fails_in_ik(panda, kitchen_scene):
    far = pin.SE3(np.eye(3), np.array([2.0, 0.0, 0.5]))
    with pytest.raises(GoalUnreachable) as err:
        plan_head(kitchen_scene, np.array(panda.spec.home), far, FAST, seed=2)
    assert err.value.evidence.check == "ik"


def test_a_head_to_a_handle_facing_away_falls_back_to_the_short_pre_grasp(panda):
    """The door swung to its stop (105 deg): its handle's face looks away from the arm, and the
    pre-grasp 10 cm behind this grasp is out of reach -- how close_door's heads failed in the open-start
    kitchen. The grasp itself is reachable, so the head backs off the profile's short distance instead."""
    scene = load_domain("kitchen").sample_scene(4)
    cabinet, door = scene.part("door1")
    q = {door.joint: door.open}
    ps = PlanningScene(panda, scene, joint_positions={"cabinet1": q})
    X_WG = handle_grasp(cabinet.link_poses(q)[door.handle_link], 0.0, -0.4, 0.0)  # the skills' grasp 0
    allowed = frozenset({f"cabinet1/{door.handle_link}"})
    home = np.array(panda.spec.home)
    profile = PlannerProfile()
    without = dataclasses.replace(profile, approach=dataclasses.replace(profile.approach, short_pre_grasp_distance=0.0))
    with pytest.raises(GoalUnreachable) as err:
        plan_head(ps, home, X_WG, without, allowed, seed=0)
    assert err.value.evidence.check == "ik"
    head = plan_head(ps, home, X_WG, profile, allowed, seed=0)
    back = panda.forward_kinematics(head.q_pregrasp).translation - X_WG.translation
    assert np.linalg.norm(back) == pytest.approx(profile.approach.short_pre_grasp_distance, abs=1e-3)
    assert np.allclose(panda.forward_kinematics(head.q_grasp).translation, X_WG.translation, atol=1e-3)


def test_joint_limit_margin_covers_the_safety_envelope():
    # control blocks motion within sigma1 of a limit: a plan that goes there would not be followed
    assert load_profile().joint_limit_margin >= load_control_config("panda").safety.sigma1
