"""Joint friction and magnetic catches for object joints, as PyBullet motors.

Why: PyBullet ignores URDF friction, and a door with nothing holding it is pushed open by a drawer
pulled from behind. Friction is a velocity motor with target 0 whose force is the friction; a catch
is a position motor towards the closed position, capped at the catch strength, active only while the
joint is within the catch angle of closed (so pulling hard enough breaks it, like a magnet).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pybullet as p

from cip_tamp.scene import Joint, Part


@dataclass
class JointDrive:
    client: int
    body: int
    index: int
    joint: Joint
    part: Part | None = None
    _caught: bool | None = field(default=None, init=False)

    @property
    def catch(self):
        return self.part.catch if self.part else None

    def update(self) -> None:
        """Switch between friction and catch; only talks to PyBullet when the mode changes."""
        caught = False
        if self.catch is not None:
            q = p.getJointState(self.body, self.index, physicsClientId=self.client)[0]
            caught = abs(q - self.part.closed) < self.catch.angle
        if caught == self._caught:
            return
        self._caught = caught
        if caught:
            p.setJointMotorControl2(self.body, self.index, p.POSITION_CONTROL, targetPosition=self.part.closed,
                                    force=self.catch.strength, physicsClientId=self.client)
        else:
            p.setJointMotorControl2(self.body, self.index, p.VELOCITY_CONTROL, targetVelocity=0.0,
                                    force=self.joint.friction, physicsClientId=self.client)

    def reset(self) -> None:
        self._caught = None
        self.update()
