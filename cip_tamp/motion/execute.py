"""Running planned trajectories in the World through control's joint-impedance tracker.

Why in chunks of one control step: between chunks the arm's tracking error and the robot's contacts
are read, so a report says how closely a plan was followed and what it touched in which phase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cip_tamp.control import ControlLoop, JointTrajectory
from cip_tamp.motion.approach import HeadPlan, TailPlan
from cip_tamp.motion.planning_scene import PlanningScene
from cip_tamp.motion.timing import Trajectory
from cip_tamp.world import World

Touch = tuple[str, str, str]  # robot link, object, object link


@dataclass(frozen=True)
class ExecutionReport:
    phase: str  # "transit", "approach", "open", "retreat"
    duration_s: float
    max_tracking_error: float  # rad, largest |q − q_d| over joints and control steps
    final_error: float  # rad, at the end (after settling)
    touches: frozenset[Touch]


def sync_from_world(scene: PlanningScene, world: World) -> None:
    """Bring the planning scene's doors and drawers to the joint positions the world reports."""
    scene.sync({name: obj.joint_positions() for name, obj in world.objects.items()})


def execute(loop: ControlLoop, trajectory: Trajectory, phase: str, settle: float = 0.2) -> ExecutionReport:
    """Track ``trajectory`` from the arm's current state; ``settle`` s of holding the end are added."""
    world = loop.world
    world.activity.phase = phase
    dt, chunk = world.dt, world.config.substeps * world.dt
    end = trajectory.duration + settle
    errors, touches, t = [], set(), 0.0
    while t < end - 1e-9:
        t1 = min(t + chunk, end)
        times = np.append(np.arange(t, t1 - 1e-9, dt), t1)
        if len(times) < 2:
            break
        loop.track(JointTrajectory(times, np.array([trajectory.sample(s)[0] for s in times])))
        q, _ = world.arm_state()
        errors.append(float(np.max(np.abs(q - trajectory.sample(t1)[0]))))
        touches |= {(c.robot_link, c.object, c.link) for c in world.contacts()}
        t = t1
    return ExecutionReport(phase, trajectory.duration, max(errors, default=0.0), errors[-1] if errors else 0.0,
                           frozenset(touches))


def open_gripper(loop: ControlLoop, seconds: float = 0.3) -> ExecutionReport:
    """Open fully while holding the arm still (the first step of every tail). Through Γ, so Γ knows the
    hand is open and the next close is sent (a command it believes already given is skipped)."""
    if loop.world.robot.spec.gripper is not None:
        loop.gripper.command(-1.0)
    q, _ = loop.world.arm_state()
    return execute(loop, Trajectory(np.stack([q, q]), ()), "open", settle=seconds)


def execute_head(loop: ControlLoop, head: HeadPlan) -> list[ExecutionReport]:
    """Transit to the pre-grasp, then the straight approach (gripper left open)."""
    return [execute(loop, head.transit, "transit"), execute(loop, head.approach, "approach")]


def execute_tail(loop: ControlLoop, tail: TailPlan) -> list[ExecutionReport]:
    """Open, retreat, then transit (home or into the next head, whose approach is run too)."""
    reports = [open_gripper(loop), execute(loop, tail.retreat, "retreat"), execute(loop, tail.transit, "transit")]
    if tail.next_head is not None:
        reports.append(execute(loop, tail.next_head.approach, "approach"))
    return reports
