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

from cip_tamp.cli.bench import import_failure, load
from cip_tamp.errors import CipTampError
from cip_tamp.learning.tasks import open_fraction
from cip_tamp.motion import (
    ArmMotions,
    MotionPlanningError,
    PlanningScene,
    disabled_pairs,
    handle_grasp,
    load_profile,
    plan_head,
)
from cip_tamp.motion.profile import CollisionConfig
from cip_tamp.paths import data_dir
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


Transit = tuple[str, int, dict, np.ndarray, np.ndarray]  # domain, scene seed, part positions, start, goal


def _pybullet_planning(transits: list[Transit], disabled_links) -> dict:
    """pybullet-planning on the same transits, in the same scenes with the parts where ours had them. Its
    modules bind ``physicsClientId=CLIENT`` at import, so ``set_client`` does not reach them: one World at
    a time, which PyBullet numbers 0."""
    try:
        import pybullet_planning as pp
    except ImportError as err:
        return {"pybullet_planning_median_ms": None,
                "pybullet_planning_reason": f"{import_failure('pybullet_planning', err)}; see benchmarks/README.md"}
    from cip_tamp.world import World

    times, solved = [], 0
    for domain, seed in dict.fromkeys((t[0], t[1]) for t in transits):
        with World.from_domain(domain, seed=seed) as world:
            if world.client != 0:
                return {"pybullet_planning_median_ms": None,
                        "pybullet_planning_reason": "another PyBullet client is open; pybullet-planning only uses client 0"}
            links = world.robot.index.links
            disabled = {pair for a, b in disabled_links for pair in ((links[a], links[b]), (links[b], links[a]))}
            for _, _, positions, q_start, q_goal in (t for t in transits if t[:2] == (domain, seed)):
                for part, value in positions.items():
                    world.set_object_joint(part, value)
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


def _compared(figures: dict, transits: list[Transit], ours_s: list[float], disabled_links) -> dict:
    """``figures`` with pybullet-planning's on ``transits`` and its ratio to our median transit time."""
    figures["transit_median_ms"] = float(np.median(ours_s) * 1e3)
    figures.update(_pybullet_planning(transits, disabled_links))
    pb = figures["pybullet_planning_median_ms"]
    figures["pybullet_planning_ratio"] = None if pb is None else float(pb / figures["transit_median_ms"])
    return figures


MULTI_CABINET_SEEDS = 6  # scenes per multi-cabinet family


def _summary(queries: list) -> dict:
    """Success, median and p95 of one group of multi-cabinet queries, failures by error."""
    ok = np.array([q.time_s for q in queries if q.failure is None])
    failures: dict[str, int] = {}
    for q in queries:
        if q.failure is not None:
            failures[q.failure] = failures.get(q.failure, 0) + 1
    timed = {"median_ms": float(np.median(ok) * 1e3), "p95_ms": float(np.percentile(ok, 95) * 1e3)} if len(ok) else {}
    return {"queries": len(queries), "success_rate": float(len(ok) / max(len(queries), 1)), **timed,
            "failures": failures}


def _chosen(families: str) -> tuple[str, ...]:
    """``--families``' multi-cabinet families, refused before any work if one is not one of them."""
    known = load("_motion_chains").MULTI_CABINET
    names = tuple(n.strip() for n in families.split(",") if n.strip())
    for name in names or ("",):
        if name not in known:
            raise CipTampError(f"--families: '{name}' is not a multi-cabinet family; known: {', '.join(known)}")
    return names


def _multi_cabinet(quick: bool, disabled_links, families: tuple[str, ...] | None = None) -> dict:
    """The multi-cabinet head/tail queries (``benchmarks/_motion_chains.py``) of ``families`` (default: all,
    the first one when ``quick``): per kind and family, the straight lines among the transits,
    pybullet-planning on the same transits."""
    chains = load("_motion_chains")
    if families is None:
        families = chains.MULTI_CABINET[:1] if quick else chains.MULTI_CABINET
    missing = [f for f in families if not (data_dir("domains") / f).is_dir()]
    if missing:  # the families are domains of their own (docs/scenes.md)
        return {"queries": 0, "reason": f"scene families missing from domains/: {', '.join(missing)}"}
    queries = chains.run_chains(families, range(1 if quick else MULTI_CABINET_SEEDS))
    figures = _summary(queries)
    figures["by_kind"] = {kind: _summary([q for q in queries if q.kind == kind]) for kind in ("head", "retreat", "home")}
    figures["by_family"] = {f: _summary([q for q in queries if q.family == f]) for f in families}
    figures["retreats_from_a_slipped_grasp"] = sum(q.followed is False for q in queries)
    timed = [q for q in queries if q.transit is not None]
    figures["transits_straight_line"] = f"{sum(q.transit[4] == 'direct' for q in timed)}/{len(timed)}"
    transits = [(q.family, q.seed, q.transit[2], q.transit[0], q.transit[1]) for q in timed]
    return _compared(figures, transits, [q.transit[3] for q in timed], disabled_links)


def _tail(motions: ArmMotions, q_grasp: np.ndarray, handle: str, next_handle: str | None, seed: int) -> None:
    """The executor's tail: the retreat, then from its end the transit home or the next skill's head."""
    motions.retreat(q_grasp, touchable(handle), seed)
    q_end = motions.last_retreat.q_end  # where the arm is once the retreat ran
    if next_handle is None:
        motions.home(q_end, seed)
    else:
        motions.head(q_end, grasp_candidates(motions.scene.link_pose("cabinet1", next_handle)),
                     touchable(next_handle), seed)


def run(quick: bool = False, families: str | None = None) -> dict:
    """The kitchen's queries and the multi-cabinet ones; ``families`` (comma-separated): only the
    multi-cabinet queries of those families, the kitchen's skipped."""
    profile = load_profile("default")
    robot = RobotModel(load_robot_spec("panda"))
    if families is not None:
        chosen = _chosen(families)
        return {"multi_cabinet": _multi_cabinet(quick, disabled_pairs(robot, profile.collision.self_collision).all,
                                                chosen)}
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
            transits.append(("kitchen", seed, {"door1": door}, home, head.q_pregrasp))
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
        "transits_straight_line": f"{direct}/{len(transits)}",
    }
    n = 5 if quick else len(transits)
    _compared(figures, transits[:n], ours[:n], scenes[0].disabled.all)
    figures["multi_cabinet"] = _multi_cabinet(quick, scenes[0].disabled.all)
    return figures


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
