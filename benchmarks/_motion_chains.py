"""Multi-cabinet head/tail queries for ``bench motion``: the motions a plan in a scene of several cabinets asks.

Why planned like this: the kitchen's fixed queries start every head from home with one cabinet in the
scene, and most of their transits are the straight line. A plan over several cabinets asks for other
motions: heads past the door it opened a step ago, transits from one cabinet's release to the next
one's pre-grasp. They are generated along the executor's path, not a separate one:

- the task plan is the families' goal, every drawer open (``benchmarks/composition.py``), solved on the
  scene as sampled, its steps in the executor's order (:class:`~cip_tamp.tamp.plan_geometry.PlanGeometry`:
  a part opened first does not block a later step's grasps where the plan allows);
- step k's head is :meth:`ArmMotions.head` from the last retreat's end (stitched; home for the first
  step) over the skill's own grasps ranked as the executor ranks them (reachable from home, by success
  rate), each with its ranking IK branch, the next grasp when one has no plan (up to ``max_candidates``);
  the parts of earlier steps stand where their skills leave them (β's threshold plus the executor's
  release margin): an open door of one cabinet is an obstacle for the next head;
- π's motion is not planned; the grasp is followed along the part's joint by seeded IK to that stop,
  which gives the release configuration the retreat (:meth:`ArmMotions.retreat`, fingers allowed on the
  handle and the panel) starts from (where the arm under σ cannot follow, π lets go there with the part
  where the hand left it; the executor's next grasp, from home, takes it on to the stop: :func:`_follow`);
  after the last step the arm is sent home (:meth:`ArmMotions.home`).

A query's time is its :class:`ArmMotions` calls (IK, approach line, transit, timing); the grasp ranking is
the executor's grasp choice and is not counted. A head with no plan still lets the chain go on from its
ranking configuration, and a failed retreat sends the next head from home, or where the arm parks beside
a door opened into home (:func:`~cip_tamp.motion.home_configuration`; the executor backs off compliantly,
then plans from there or from home), so one failure does not hide the queries after it.
"""

# No ``from __future__ import annotations``: ``cip-tamp bench`` loads this file outside sys.modules, where
# dataclasses cannot resolve string annotations.
import copy
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from cip_tamp.cip.grasps import ObjectGrasp
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.reachability import reachable_grasps
from cip_tamp.control.loop import load_control_config
from cip_tamp.motion import (
    ArmMotions,
    MotionPlanningError,
    PlanningScene,
    Trajectory,
    home_configuration,
    load_profile,
)
from cip_tamp.paths import data_dir
from cip_tamp.robot import IKConfig, NoIKSolution, RobotModel, load_robot_spec, solve_ik
from cip_tamp.scene import Scene, load_domain
from cip_tamp.scene.planning_domain import load_planning_domain
from cip_tamp.tamp.executor_config import ExecutorConfig
from cip_tamp.tamp.goals import parse_goal
from cip_tamp.tamp.library import SkillLibrary
from cip_tamp.tamp.plan_geometry import PlanGeometry
from cip_tamp.tamp.planner import PlanStep, plan_task
from cip_tamp.tamp.scene_view import SceneView
from cip_tamp.tamp.skill_attempt import executable

MULTI_CABINET = ("kitchen_side_by_side", "kitchen_two_right", "kitchen_stacked", "kitchen_three")
FOLLOW_STEPS = 12  # IK points along the part's travel while π holds the grasp
SIGMA2 = load_control_config("panda").safety.sigma2  # rad: σ's restoring torque keeps a joint this far from its limit


@dataclass
class Query:
    """One planning call of a chain and what came of it (filled in as it is asked)."""

    kind: str  # head, retreat or home
    family: str
    seed: int
    part: str
    time_s: float = float("nan")
    failure: str | None = None
    detail: str = ""  # the error's message: which check, which pairs
    transit: tuple | None = None  # (q_start, q_goal, part positions, our transit planning s, status)
    followed: bool | None = None  # a retreat: whether the arm followed the part to its stop holding the grasp
    release: tuple | None = None  # a retreat: (where π let go, the configuration it starts from; part positions)


@dataclass
class Chain:
    """One scene's plan, walked: the planning scene with parts moved as the steps go, and the queries."""

    family: str
    seed: int
    scene: Scene
    ps: PlanningScene
    motions: ArmMotions
    positions: dict[str, float] = field(default_factory=dict)  # part -> joint position
    queries: list[Query] = field(default_factory=list)

    def move(self, part: str, value: float) -> None:
        obj, pt = self.scene.part(part)
        self.positions[part] = value
        self.ps.sync({obj.name: {pt.joint: value}})

    def sync(self) -> None:
        """The planning scene posed as the chain has left the parts (a check may pose it otherwise)."""
        for part, value in self.positions.items():
            self.move(part, value)


def every_drawer_open(view: SceneView) -> str:
    """The families' goal (``benchmarks/composition.py``): every drawer of the scene open, 2 steps a cabinet."""
    drawers = sorted(name for name, kind in view.object_types().items() if kind == "drawer")
    return "(and " + " ".join(f"(open {d})" for d in drawers) + ")"


def _stop(chain: Chain, part: str, skill: CIP) -> float:
    """Where the skill leaves ``part``: β tightened by the executor's release margin (its follow-through)."""
    _, pt = chain.scene.part(part)
    band = skill.spec.success.joint.tightened(ExecutorConfig().release_margin)
    fraction = band.at_least if band.at_least is not None else band.at_most
    return pt.closed + fraction * (pt.open - pt.closed)


def _head(chain: Chain, skill: CIP, part: str, q_now: np.ndarray, seed: int,
          max_candidates: int) -> tuple[ObjectGrasp, np.ndarray] | None:
    """The step's head over the skill's ranked grasps; returns (the grasp, its configuration) to follow,
    or None when no grasp is reachable at all."""
    obj, pt = chain.scene.part(part)
    home = np.asarray(chain.ps.robot.spec.home, dtype=float)
    reach = reachable_grasps(chain.ps, skill.initiation.grasps, chain.ps.link_pose(obj.name, pt.handle_link),
                             q_start=home)
    by_index = {r.index: r for r in reach.reachable}
    ranked = [by_index[i] for i in skill.initiation.ranked_by_success(list(by_index))][:max_candidates]
    query = Query("head", chain.family, chain.seed, part)
    chain.queries.append(query)
    if not ranked:
        query.failure = "NoReachableGrasp"
        return None
    allowed, start, failure = frozenset({f"{obj.name}/{pt.handle_link}"}), time.perf_counter(), None
    for k, grasp in enumerate(ranked):
        try:
            head = chain.motions.head(q_now, grasp.X_WG, allowed, seed + k, grasp.ik.q)
        except MotionPlanningError as err:
            failure = err
            continue
        query.time_s = time.perf_counter() - start
        query.transit = (head.path.waypoints[0], head.q_pregrasp, dict(chain.positions), head.path.planning_time_s,
                         head.path.status)
        return skill.initiation.grasps[grasp.index], head.q_grasp
    query.failure, query.detail = type(failure).__name__, str(failure)
    return skill.initiation.grasps[ranked[0].index], ranked[0].ik.q


def _follow(chain: Chain, part: str, grasp: ObjectGrasp, q: np.ndarray, stop: float) -> tuple[np.ndarray, bool]:
    """The arm holding ``grasp`` while the part moves towards ``stop`` (seeded IK along the joint), as π
    leaves it, and whether it followed all the way. Where the grasp leaves what the arm can do under
    control -- a joint past σ2 of its limit (σ's restoring torque holds it out: a door's swing turns the
    wrist there), or the arm against anything but the part it holds (a neighbouring cabinet's open door,
    itself) -- the arm stays at the last configuration that held it, and so does the part: a held door
    follows the hand, it does not swing on through it. π lets go there, short of β."""
    obj, pt = chain.scene.part(part)
    ik, held = IKConfig(restarts=1, solutions=1), frozenset({f"{obj.name}/{pt.handle_link}", f"{obj.name}/{pt.link}"})
    reach = copy.copy(chain.ps.robot)  # IK clips to the box σ lets a held arm into
    reach.lower, reach.upper = reach.lower + SIGMA2, reach.upper - SIGMA2
    for value in np.linspace(chain.positions[part], stop, FOLLOW_STEPS + 1)[1:]:
        last = chain.positions[part]
        chain.move(part, float(value))
        try:
            q_next = solve_ik(reach, grasp.in_world(chain.ps.link_pose(obj.name, pt.handle_link)), q, config=ik)[0].q
        except NoIKSolution:
            q_next = None
        if q_next is None or chain.ps.colliding_pairs(q_next, held):
            chain.move(part, last)
            return q, False
        q = q_next
    return q, True


def _timed(chain: Chain, query: Query, call: Callable[[], Trajectory]) -> bool:
    """Run one planning call as ``query``; a home transit keeps what it planned for the comparison."""
    chain.queries.append(query)
    start = time.perf_counter()
    try:
        result = call()
    except MotionPlanningError as err:
        query.failure, query.detail = type(err).__name__, str(err)
        return False
    query.time_s = time.perf_counter() - start
    if query.kind == "home":  # the whole call: a transit home may try several planner seeds
        status = "direct" if len(result.waypoints) == 2 else "planned"
        query.transit = (result.waypoints[0], result.waypoints[-1], dict(chain.positions), query.time_s, status)
    return True


def walk(family: str, seed: int, library: SkillLibrary, robot: RobotModel) -> Chain:
    """Plan every drawer open in scene ``seed`` of ``family`` and ask every motion its steps need, in order."""
    profile, config = load_profile("default"), ExecutorConfig()
    domain = load_domain(family)
    scene = domain.sample_scene(seed)
    ps = PlanningScene(robot, scene, profile.collision)
    chain = Chain(family, seed, scene, ps, ArmMotions(ps, profile))
    for part, (_, pt) in scene.parts.items():
        chain.move(part, scene.initial_positions().get(part, pt.closed))
    view = SceneView(domain, scene, chain.positions)
    goal, runnable = parse_goal(every_drawer_open(view)), {}

    def step_part(step: PlanStep) -> tuple[CIP, str]:
        if step.skill not in runnable:
            runnable[step.skill] = executable(library.get(step.skill))
        skill = runnable[step.skill]
        return skill, step.binding[skill.spec.success.object]

    plan = plan_task(load_planning_domain(family), library, view, goal)
    plan = PlanGeometry(ps, profile, step_part, chain.sync).ordered(plan, goal, library)  # the executor's order
    q_now = np.asarray(robot.spec.home, dtype=float)
    for k, step in enumerate(plan.steps):
        skill, part = step_part(step)
        obj, pt = scene.part(part)
        held = _head(chain, skill, part, q_now, seed + 100 * k, config.max_candidates)
        stop = _stop(chain, part, skill)
        retreat = Query("retreat", family, seed, part)
        if held is None:
            chain.move(part, stop)
            retreat.failure = "NoGrasp"
            chain.queries.append(retreat)
            q_now = home_configuration(ps)
            continue
        release, retreat.followed = _follow(chain, part, *held, stop)
        retreat.release = release, dict(chain.positions)
        allowed = frozenset({f"{obj.name}/{pt.handle_link}", f"{obj.name}/{pt.link}"})
        planned = _timed(chain, retreat, partial(chain.motions.retreat, release, allowed, seed + 100 * k))
        chain.move(part, stop)  # short of β: the executor's next grasp takes it on, from home (not asked here)
        q_now = chain.motions.last_retreat.q_end if planned and retreat.followed else home_configuration(ps)
    _timed(chain, Query("home", family, seed, "-"), partial(chain.motions.home, q_now, seed))
    return chain


def run_chains(families: tuple[str, ...] = MULTI_CABINET, seeds: range = range(8)) -> list[Query]:
    """Every query of every scene's plan, families in order."""
    robot = RobotModel(load_robot_spec("panda"))
    library = SkillLibrary.load(data_dir("skills"))
    return [q for family in families for seed in seeds for q in walk(family, seed, library, robot).queries]
