"""Running a planned joint trajectory in the World through the joint-impedance tracker.

Why here, not in ``motion``: planning stands on its own model (so it could drive a real robot); what
runs a plan is the controller. Why in chunks of one control step: between chunks the arm's tracking
error and the robot's contacts are read, so a report says how closely a plan was followed and what it
touched in which phase.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

from cip_tamp.control.action import encode_action
from cip_tamp.control.joint_impedance import JointTrajectory
from cip_tamp.control.loop import ControlLoop

Touch = tuple[str, str, str]  # robot link, object, object link


class Timed(Protocol):
    """A timed joint trajectory (:class:`cip_tamp.motion.Trajectory`): held at its end after ``duration``."""

    @property
    def duration(self) -> float: ...

    def sample(self, t: float) -> tuple[np.ndarray, ...]: ...


@dataclass(frozen=True)
class Hold:
    """Stay at ``q``: the trajectory of a phase where only the hand moves."""

    q: np.ndarray
    duration: float = 0.0

    def sample(self, t: float) -> tuple[np.ndarray, ...]:
        return (self.q.copy(),)


@dataclass(frozen=True)
class ExecutionReport:
    phase: str  # "transit", "approach", "open", "retreat", "recover"
    duration_s: float
    max_tracking_error: float  # rad, largest |q − q_d| over joints and control steps
    final_error: float  # rad, at the end (after settling)
    touches: frozenset[Touch]


def execute(loop: ControlLoop, trajectory: Timed, phase: str, settle: float = 0.2) -> ExecutionReport:
    """Track ``trajectory`` from the arm's current state; ``settle`` s of holding the end are added."""
    world = loop.world
    world.activity.phase = phase  # a recording's caption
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


def execute_all(loop: ControlLoop, segments: Iterable[tuple[str, Timed]]) -> list[ExecutionReport]:
    """Named trajectories run one after the other (a head's transit then its approach)."""
    return [execute(loop, trajectory, phase) for phase, trajectory in segments]


def open_gripper(loop: ControlLoop, seconds: float = 0.3) -> ExecutionReport:
    """Open fully while holding the arm still (the first step of every tail). Through Γ, so Γ knows the
    hand is open and the next close is sent (a command it believes already given is skipped)."""
    if loop.world.robot.spec.gripper is not None:
        loop.gripper.command(-1.0)
    return execute(loop, Hold(loop.world.arm_state()[0]), "open", settle=seconds)


def back_off(loop: ControlLoop, axis: np.ndarray, distance: float = 0.12, steps: int = 12) -> ExecutionReport:
    """Move the open hand back along its approach ``axis`` (TCP frame) under the impedance controller:
    soft, so it slides off whatever it leans on, where a planned (stiff) retreat was refused. Reported as
    a retreat (it is the tail's way out; no joint plan, so no tracking error) with what it touched."""
    axis = np.asarray(axis, dtype=float)
    loop.world.activity.phase = "retreat"
    X_WT0 = loop.world.proprioception().X_WT
    kp, kr = np.full(3, 150.0), np.full(3, 50.0)
    touches: set[Touch] = set()
    for k in range(1, steps + 1):
        X_WD = X_WT0 * pin.SE3(np.eye(3), -distance * k / steps * axis / np.linalg.norm(axis))
        loop.step(encode_action(loop.world.proprioception().X_WT, X_WD, kp, kr, -1.0, loop.config.action))
        touches |= {(c.robot_link, c.object, c.link) for c in loop.world.contacts()}
    return ExecutionReport("retreat", steps / loop.world.config.control_hz, 0.0, 0.0, frozenset(touches))
