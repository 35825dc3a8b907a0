"""Motion figures: head and tail queries around the kitchen cabinet, door closed and open.

Queries (fixed): kitchen scenes 0..7; with the door closed, the head to the door handle and the tail
from it back home; with the door open at 1.466 rad (the door skill's success threshold), the same for the door handle and for the drawer
handle, plus the stitched tail door → drawer: 7 per scene. A head runs from home (IK, approach line,
transit, timing) over ten grasp candidates (turned 0, ±0.25, ±0.5 rad about the bar × two wrist rolls), as
a grasp list from perception would be; a tail runs from that head's grasp (retreat, transit, timing).
A tail whose head failed counts as failed. The approach and the retreat may touch the part being
grasped (its panel and handle); transits touch nothing. ``pybullet_planning_*``: the same transits (home → our
pre-grasp configuration) planned by pybullet-planning's BiRRT with PyBullet collision checks at its
default resolution, against our transit-only planning time.
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from cip_tamp.cli.bench import import_failure
from cip_tamp.learning.tasks import open_fraction
from cip_tamp.motion import (
    ArmMotions,
    MotionPlanningError,
    PlanningScene,
    handle_grasp,
    load_profile,
    plan_head,
)
from cip_tamp.motion.profile import CollisionConfig
from cip_tamp.robot import RobotModel, load_robot_spec
from cip_tamp.scene import Scene, load_domain


def touchable(handle: str) -> frozenset[str]:
    """The part being grasped (its handle and its panel) may be touched while approaching it."""
    part = handle.removesuffix("_handle")
    return frozenset({f"cabinet1/{handle}", f"cabinet1/{part}"})


def grasp_candidates(X_WH: pin.SE3) -> list[pin.SE3]:
    """Ten grasps turned about the bar: the kitchen's handles need oblique approaches (domains/kitchen)."""
    return [handle_grasp(X_WH, roll, turn) for turn in (0.5, -0.5, 0.25, -0.25, 0.0) for roll in (0.0, np.pi)]


def _door_open(scene: Scene) -> float:
    """The door's angle where its skill's β stops: the 'open' predicate's fraction of its travel."""
    _, part = scene.part("door1")
    return part.closed + open_fraction("kitchen") * (part.open - part.closed)


def _queries(seeds: range, door_open: float) -> list[tuple[int, float, str, str | None]]:
    """(scene seed, door angle, handle link, next handle for a stitched tail)."""
    out = []
    for seed in seeds:
        out += [(seed, 0.0, "door1_handle", None), (seed, door_open, "door1_handle", None),
                (seed, door_open, "drawer1_handle", None), (seed, door_open, "door1_handle", "drawer1_handle")]
    return out


def _checks_per_s(scene: PlanningScene, robot: RobotModel, n: int) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    Q = np.array([robot.random_configuration(rng) for _ in range(n)])
    start = time.perf_counter()
    free = Q[[not scene.checker.in_collision(q) for q in Q]]
    single = n / (time.perf_counter() - start)
    start = time.perf_counter()
    scene.checker.any_in_collision(free)  # all free: every row is checked, as on a valid edge
    return single, len(free) / (time.perf_counter() - start)


def _checker_figures(coal: PlanningScene, robot: RobotModel, scene: Scene, quick: bool) -> dict:
    """Collision checks per second: coal (the scene planned in) single and batched, python-fcl alike."""
    single, batched = _checks_per_s(coal, robot, 500 if quick else 3000)
    fcl_single, fcl_batched = _checks_per_s(PlanningScene(robot, scene, CollisionConfig(backend="fcl")), robot,
                                            200 if quick else 1000)
    return {"collision_checks_per_s": float(batched), "coal_single_checks_per_s": float(single),
            "fcl_single_checks_per_s": float(fcl_single), "fcl_batched_checks_per_s": float(fcl_batched)}


def _pybullet_planning(transits: list[tuple[np.ndarray, np.ndarray, int, float]], disabled_links) -> dict:
    """pybullet-planning on the same transits. Its modules bind ``physicsClientId=CLIENT`` at import, so
    ``set_client`` does not reach them: one World at a time, which PyBullet numbers 0."""
    try:
        import pybullet_planning as pp
    except ImportError as err:
        return {"pybullet_planning_median_ms": None,
                "pybullet_planning_reason": f"{import_failure('pybullet_planning', err)}; see benchmarks/README.md"}
    from cip_tamp.world import World

    times, solved = [], 0
    for seed in sorted({t[2] for t in transits}):
        with World.from_domain("kitchen", seed=seed) as world:
            if world.client != 0:
                return {"pybullet_planning_median_ms": None,
                        "pybullet_planning_reason": "another PyBullet client is open; pybullet-planning only uses client 0"}
            links = world.robot.index.links
            disabled = {pair for a, b in disabled_links for pair in ((links[a], links[b]), (links[b], links[a]))}
            for q_start, q_goal, _, door in (t for t in transits if t[2] == seed):
                world.set_object_joint("door1", door)
                world.set_arm_positions(q_start)
                start = time.perf_counter()
                path = pp.plan_joint_motion(world.robot.body, world.robot.arm, list(q_goal),
                                            obstacles=[o.body for o in world.objects.values()], self_collisions=True,
                                            disabled_collisions=disabled, max_time=5.0)
                times.append(time.perf_counter() - start)
                solved += path is not None
    figures = {"pybullet_planning_median_ms": float(np.median(times) * 1e3), "pybullet_planning_solved": solved,
               "pybullet_planning_queries": len(times)}
    if solved < len(times):  # a refused or failed call returns early and makes the median look fast
        figures["pybullet_planning_reason"] = f"{len(times) - solved} queries refused or unsolved; median over all calls"
    return figures


def _tail(motions: ArmMotions, q_grasp: np.ndarray, handle: str, next_handle: str | None, seed: int) -> None:
    """The executor's tail: the retreat, then from its end the transit home or the next skill's head."""
    motions.retreat(q_grasp, touchable(handle), seed)
    q_end = motions.last_retreat.q_end  # where the arm is once the retreat ran
    if next_handle is None:
        motions.home(q_end, seed)
    else:
        motions.head(q_end, grasp_candidates(motions.scene.link_pose("cabinet1", next_handle)),
                     touchable(next_handle), seed)


def run(quick: bool = False) -> dict:
    profile = load_profile("default")
    robot = RobotModel(load_robot_spec("panda"))
    domain = load_domain("kitchen")
    home = np.array(robot.spec.home)
    times, failures, transits, ours, direct, checks = [], {}, [], [], 0, 0
    scenes: dict[int, PlanningScene] = {}

    def failed(err: MotionPlanningError, count: int) -> None:
        failures[type(err).__name__] = failures.get(type(err).__name__, 0) + count
        times.extend([np.inf] * count)

    for seed, door, handle, next_handle in _queries(range(2 if quick else 8), _door_open(domain.sample_scene(0))):
        if seed not in scenes:
            scenes[seed] = PlanningScene(robot, domain.sample_scene(seed), profile.collision)
        ps = scenes[seed]
        ps.sync({"cabinet1": {"door1_hinge": door}})
        c0 = ps.checker.checks
        start = time.perf_counter()
        try:
            head = plan_head(ps, home, grasp_candidates(ps.link_pose("cabinet1", handle)), profile, touchable(handle),
                             seed)
        except MotionPlanningError as err:
            failed(err, 1 if next_handle else 2)
            continue
        if next_handle is None:  # the stitched query times only its tail
            times.append(time.perf_counter() - start)
            transits.append((home, head.q_pregrasp, seed, door))
            ours.append(head.path.planning_time_s)
            direct += head.path.status == "direct"
        start = time.perf_counter()
        try:
            _tail(ArmMotions(ps, profile), head.q_grasp, handle, next_handle, seed)
        except MotionPlanningError as err:
            failed(err, 1)
        else:
            times.append(time.perf_counter() - start)
        checks += ps.checker.checks - c0
    ok = np.array([t for t in times if np.isfinite(t)])
    figures = {
        "queries": len(times),
        "success_rate": float(len(ok) / len(times)),
        "median_ms": float(np.median(ok) * 1e3),
        "p95_ms": float(np.percentile(ok, 95) * 1e3),
        "max_ms": float(np.max(ok) * 1e3),
        "failures": failures,
        **_checker_figures(scenes[0], robot, domain.sample_scene(0), quick),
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
