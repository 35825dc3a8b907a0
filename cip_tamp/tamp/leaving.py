"""Leaving a part where no retreat was planned: a back-off checked in the planning scene first.

Why: when no straight retreat can be planned (IK fails along it from a wrist near its limit), the hand
backs off compliantly along its approach axis -- and that motion was checked against nothing: in
kitchen_three (seed 1) it drove the forearm into the door of the neighbouring cabinet opened before.
Here the back-off goes as far as a line at the arm's true joint limits (the compliant controller is not
held to the planner's margin) touches nothing but the part let go of, and not at all if no such line
exists; what is left is freed by the checked jiggle (:func:`~cip_tamp.motion.plan_clear`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cip_tamp.control import ControlLoop, ExecutionReport, execute
from cip_tamp.motion import (
    ArmMotions,
    MotionPlanningError,
    PlannerProfile,
    PlanningEvidence,
    PlanningScene,
    approach_axis,
    plan_clear,
)
from cip_tamp.motion.approach import cartesian_line
from cip_tamp.world import World

BACK_OFF_DISTANCES = (0.12, 0.08, 0.04)  # m, tried longest first: the compliant back-off's own and shorter


def back_off_distance(scene: PlanningScene, q: np.ndarray, profile: PlannerProfile, allowed: frozenset[str],
                      seed: int = 0) -> float:
    """The longest of :data:`BACK_OFF_DISTANCES` the hand can back off along its approach axis from ``q``
    touching no scene link but ``allowed`` (the part let go of); 0.0 if none."""
    unbounded = dataclasses.replace(profile, joint_limit_margin=0.0)
    X_WG = scene.robot.forward_kinematics(q)
    evidence = PlanningEvidence(np.asarray(q, dtype=float), None, "back-off", "not run", 0.0, seed)
    for distance in BACK_OFF_DISTANCES:
        try:
            cartesian_line(scene, q, X_WG, -distance * approach_axis(profile), unbounded, allowed, evidence)
        except MotionPlanningError:
            continue
        return distance
    return 0.0


def touching(world: World) -> frozenset[str]:
    """The ``object/link`` names the arm touches now: what a recovery starting here leaves, not brushes."""
    return frozenset(f"{c.object}/{c.link}" for c in world.contacts())


def free_arm(loop: ControlLoop, scene: PlanningScene, motions: ArmMotions, seed: int) -> list[ExecutionReport]:
    """The arm freed where no retreat was planned (after a back-off, or none): the checked jiggle off
    what it touches (walking towards home instead dragged an opened door shut), then a retreat if one
    can be planned from there. The planning scene is synced before each plan."""
    reports = []
    _sync(scene, loop.world)
    recover = plan_clear(scene, loop.world.arm_state()[0], seed)
    if recover is not None:
        reports.append(execute(loop, recover, "recover", settle=0.1))
    _sync(scene, loop.world)  # the move off the door may have nudged it
    try:
        reports.append(execute(loop, motions.retreat(loop.world.arm_state()[0], seed=seed), "retreat"))
    except MotionPlanningError:  # the hand has backed off already: a transit home will do
        pass
    return reports


def _sync(scene: PlanningScene, world: World) -> None:
    scene.sync(world.object_joint_positions())
