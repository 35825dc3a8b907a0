"""Joint friction, viscous damping, magnetic catches and hard stops for object joints, as PyBullet motors.

Why motors: PyBullet ignores URDF friction, and a door with nothing holding it is pushed open by a
drawer pulled from behind. Friction is a velocity motor with target 0 whose force is the friction; a catch
is a position motor towards the closed position, capped at the catch strength, active only while the
joint is within the catch angle of closed (so pulling hard enough breaks it, like a magnet).

Why damping is a motor too: PyBullet applies URDF joint damping as an explicit torque ``-c q'`` before
each step, unstable once ``c dt`` exceeds about twice the joint's inertia (a 2 kg door: c ~ 35 Nms at
240 Hz). Measured: a door with damping 50-5000 flipped its velocity every step at PyBullet's 100 rad/s
cap and ended 4-25 deg past its closed stop. Here the URDF damping is off and the velocity motor's force
cap is ``friction + c |q'|``: it brakes the joint at most to rest, never reverses it, whatever ``c``.

Why hard stops: PyBullet's limit constraint only acts once a joint is already past its limit, so a
joint overshoots by one step of travel (a 0.4 kg lever pushed with 30 N: 0.04 rad), and an overshoot
deeper than the split-impulse threshold is never corrected (it stayed there). So a step that would carry
the joint past a limit (at its velocity extrapolated from the last step) instead ends at it, by a stiff
velocity motor; from there PyBullet's one-sided limit holds it against any further push, and the joint
is free to leave.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pybullet as p

from cip_tamp.scene import Joint, Part

STOP_FORCE = 1e5  # N or Nm: stiffer than anything a robot can push with
STOP_DEPTH = 1e-5  # a stop lands this far past the limit, so PyBullet's limit row engages next step


@dataclass
class JointDrive:
    client: int
    body: int
    index: int
    joint: Joint
    part: Part | None = None
    _mode: str | None = field(default=None, init=False)
    _last_dq: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        p.changeDynamics(self.body, self.index, jointDamping=0.0, physicsClientId=self.client)
        self.dt = p.getPhysicsEngineParameters(physicsClientId=self.client)["fixedTimeStep"]

    @property
    def catch(self):
        return self.part.catch if self.part else None

    def update(self) -> None:
        """Before a step: a hard stop if the step would cross a limit, else the catch or friction + damping."""
        q, dq = p.getJointState(self.body, self.index, physicsClientId=self.client)[:2]
        after = q + (2.0 * dq - self._last_dq) * self.dt  # the velocity extrapolated: a push accelerates it
        self._last_dq = dq
        # Only a joint moving into a limit is stopped: one resting on it (a hair past it, where the last
        # stop left it) must stay free to leave, or the stop would pin it there against any pull.
        stop = (self.joint.upper + STOP_DEPTH if after > self.joint.upper and dq > 0.0
                else self.joint.lower - STOP_DEPTH if after < self.joint.lower and dq < 0.0 else None)
        if stop is not None:
            self._mode = "stop"
            self._velocity_motor((stop - q) / self.dt, STOP_FORCE)
            return
        caught = self.catch is not None and abs(q - self.part.closed) < self.catch.angle
        if caught and self._mode == "caught":
            return
        if caught:
            self._mode = "caught"
            p.setJointMotorControl2(self.body, self.index, p.POSITION_CONTROL, targetPosition=self.part.closed,
                                    force=self.catch.strength, physicsClientId=self.client)
        elif self._mode != "free" or self.joint.damping > 0.0:
            self._mode = "free"
            self._velocity_motor(0.0, self.joint.friction + self.joint.damping * abs(dq))

    def _velocity_motor(self, velocity: float, force: float) -> None:
        p.setJointMotorControl2(self.body, self.index, p.VELOCITY_CONTROL, targetVelocity=velocity, force=force,
                                physicsClientId=self.client)

    def reset(self) -> None:
        self._mode, self._last_dq = None, 0.0
        self.update()
