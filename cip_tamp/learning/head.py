"""Bring the hand to a start grasp: by executing the head in the world, or by teleporting (training).

Why both: evaluation and the shipped skills start where the executor's head (:func:`cip_tamp.motion.
plan_head`: OMPL transit to the pre-grasp, then the straight approach, on the start grasp's IK branch)
actually leaves the arm; training resets by teleporting to the same grasp configuration because it is
~10× cheaper. ``tests/test_learning_env.py`` checks the two give the same start state (TCP within a few
mm, the grasp held).
"""

from __future__ import annotations

from typing import Literal

from cip_tamp.control import ControlLoop, execute_all
from cip_tamp.learning.grasps import StartGrasp
from cip_tamp.motion import PlannerProfile, PlanningScene, plan_head

StartMode = Literal["teleport", "head"]


def move_to_grasp(loop: ControlLoop, mode: StartMode, scene: PlanningScene, profile: PlannerProfile,
                  grasp: StartGrasp, allowed: frozenset[str], seed: int) -> None:
    """Open hand at the grasp configuration, by ``mode``; σ's state restarts from there."""
    world = loop.world
    width = world.robot.spec.gripper.max_width
    if mode == "teleport":
        world.set_arm_positions(grasp.q, width)
    else:
        world.command_gripper(width)
        head = plan_head(scene, world.arm_state()[0], grasp.X_WG, profile, allowed, seed, q_grasp=grasp.q)
        execute_all(loop, head.segments())
    loop.reset()
