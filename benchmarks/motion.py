"""Motion figures: head and tail queries around the kitchen cabinet, door closed and open.

Queries (fixed): kitchen scenes 0..7; with the door closed, the head to the door handle and the tail
from it back to READY; with the door open at 1.4 rad, the same for the door handle and for the drawer
handle, plus the stitched tail door → drawer: 7 per scene. A head runs from READY (IK, approach line,
transit, timing) and tries the two wrist rolls in turn, as a grasp list would; a tail runs from that
head's grasp (retreat, transit, timing). A tail whose head failed counts as failed. Grasps approach
15° off horizontal (horizontal onto the drawer's horizontal bar sits at the Panda's wrist limit).
READY is the spec's home with the shoulder pulled back 0.3 rad: the home itself lies in the open
door's sweep in some scenes (door >= 1.2 rad). ``pybullet_planning_*``: the same transits (READY →
our pre-grasp configuration) planned by pybullet-planning's BiRRT with PyBullet collision checks at
its default resolution, against our transit-only planning time.
"""

from __future__ import annotations

import time

import numpy as np

from cip_tamp.motion import (
    HeadPlan,
    MotionPlanningError,
    PlanningScene,
    handle_grasp,
    load_profile,
    plan_head,
    plan_tail,
)
from cip_tamp.motion.profile import CollisionConfig, PlannerProfile
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.scene import load_domain

DOOR_OPEN = 1.4
TILT = np.radians(15.0)
ROLLS = (0.0, np.pi)


def _queries(seeds: range) -> list[tuple[int, float, str, str | None]]:
    """(scene seed, door angle, handle link, next handle for a stitched tail)."""
    out = []
    for seed in seeds:
        out += [(seed, 0.0, "door1_handle", None), (seed, DOOR_OPEN, "door1_handle", None),
                (seed, DOOR_OPEN, "drawer1_handle", None), (seed, DOOR_OPEN, "door1_handle", "drawer1_handle")]
    return out


def _head(ps: PlanningScene, start: np.ndarray, handle: str, profile: PlannerProfile, seed: int) -> HeadPlan:
    """The first wrist roll that plans; the last failure if none does."""
    X_WH = ps.link_pose("cabinet1", handle)
    for k, roll in enumerate(ROLLS):
        try:
            return plan_head(ps, start, handle_grasp(X_WH, roll, TILT), profile, seed=seed)
        except MotionPlanningError:
            if k == len(ROLLS) - 1:
                raise
    raise AssertionError("unreachable")


def _checks_per_s(scene: PlanningScene, robot: RobotModel, n: int) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    Q = np.array([robot.random_configuration(rng) for _ in range(n)])
    start = time.perf_counter()
    free = Q[[not scene.checker.in_collision(q) for q in Q]]
    single = n / (time.perf_counter() - start)
    start = time.perf_counter()
    scene.checker.any_in_collision(free)  # all free: every row is checked, as on a valid edge
    return single, len(free) / (time.perf_counter() - start)


def _pybullet_planning(transits: list[tuple[np.ndarray, np.ndarray, int, float]], disabled_links) -> dict:
    try:
        import pybullet_planning as pp
    except ImportError as err:
        return {"pybullet_planning_median_ms": None, "pybullet_planning_reason": f"not installed ({err})"}
    from cip_tamp.world import World

    times, solved, worlds = [], 0, {}
    try:
        for q_start, q_goal, seed, door in transits:
            if seed not in worlds:
                worlds[seed] = World.from_domain("kitchen", seed=seed)
            world = worlds[seed]
            world.set_object_joint("door1", door)
            world.set_arm_positions(q_start)
            pp.set_client(world.client)
            links = world.robot.index.links
            disabled = {pair for a, b in disabled_links for pair in ((links[a], links[b]), (links[b], links[a]))}
            start = time.perf_counter()
            path = pp.plan_joint_motion(world.robot.body, world.robot.arm, list(q_goal),
                                        obstacles=[o.body for o in world.objects.values()], self_collisions=True,
                                        disabled_collisions=disabled, max_time=5.0)
            times.append(time.perf_counter() - start)
            solved += path is not None
    finally:
        for world in worlds.values():
            world.close()
    figures = {"pybullet_planning_median_ms": float(np.median(times) * 1e3), "pybullet_planning_solved": solved,
               "pybullet_planning_queries": len(times)}
    if solved < len(times):  # its check_initial_end refuses at once: those calls make its median look fast
        figures["pybullet_planning_reason"] = f"{len(times) - solved} queries refused or unsolved; median over all calls"
    return figures


def run(quick: bool = False) -> dict:
    profile = load_profile("default")
    robot = RobotModel(load_robot_spec("panda"))
    domain = load_domain("kitchen")
    ready = np.array(robot.spec.home) + np.array([0.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0])
    times, failures, transits, ours, direct, checks = [], {}, [], [], 0, 0
    scenes: dict[int, PlanningScene] = {}

    def failed(err: MotionPlanningError, count: int) -> None:
        failures[type(err).__name__] = failures.get(type(err).__name__, 0) + count
        times.extend([np.inf] * count)

    for seed, door, handle, next_handle in _queries(range(2 if quick else 8)):
        if seed not in scenes:
            scenes[seed] = PlanningScene(robot, domain.sample_scene(seed), profile.collision)
        ps = scenes[seed]
        ps.sync({"cabinet1": {"door1_hinge": door}})
        c0 = ps.checker.checks
        start = time.perf_counter()
        try:
            head = _head(ps, ready, handle, profile, seed)
        except MotionPlanningError as err:
            failed(err, 1 if next_handle else 2)
            continue
        if next_handle is None:  # the stitched query times only its tail
            times.append(time.perf_counter() - start)
            transits.append((ready, head.q_pregrasp, seed, door))
            ours.append(head.path.planning_time_s)
            direct += head.path.status == "direct"
        X_next = None if next_handle is None else handle_grasp(ps.link_pose("cabinet1", next_handle), ROLLS[0], TILT)
        start = time.perf_counter()
        try:
            plan_tail(ps, head.q_grasp, profile, next_grasp=X_next, seed=seed, q_home=ready)
        except MotionPlanningError as err:
            failed(err, 1)
        else:
            times.append(time.perf_counter() - start)
        checks += ps.checker.checks - c0
    ok = np.array([t for t in times if np.isfinite(t)])
    single, batched = _checks_per_s(scenes[0], robot, 500 if quick else 3000)
    fcl = PlanningScene(robot, domain.sample_scene(0), CollisionConfig(backend="fcl"))
    fcl_single, fcl_batched = _checks_per_s(fcl, robot, 200 if quick else 1000)
    figures = {
        "queries": len(times),
        "success_rate": float(len(ok) / len(times)),
        "median_ms": float(np.median(ok) * 1e3),
        "p95_ms": float(np.percentile(ok, 95) * 1e3),
        "max_ms": float(np.max(ok) * 1e3),
        "failures": failures,
        "collision_checks_per_s": float(batched),
        "coal_single_checks_per_s": float(single),
        "fcl_single_checks_per_s": float(fcl_single),
        "fcl_batched_checks_per_s": float(fcl_batched),
        "checks_per_query": float(checks / max(len(ok), 1)),
        "transit_median_ms": float(np.median(ours) * 1e3),
        "transits_straight_line": f"{direct}/{len(transits)}",
    }
    figures.update(_pybullet_planning(transits[: 5 if quick else len(transits)], scenes[0].disabled.all))
    pb = figures["pybullet_planning_median_ms"]
    figures["pybullet_planning_ratio"] = None if pb is None else float(pb / figures["transit_median_ms"])
    return figures


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
