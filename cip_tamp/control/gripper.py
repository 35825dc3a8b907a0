"""The grasp controller Γ: open or close with a commanded force, and grasp detection.

A grasp is detected when every finger pad touches the target link with at least ``contact_force``
(N) -- one pad alone is a push, not a hold. The action's gripper entry closes when > 0 and opens
otherwise (robosuite's sign); the command is sent only when it changes, since the finger motors
hold their target.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from cip_tamp.errors import CipTampError
from cip_tamp.schema import require
from cip_tamp.world import World


@dataclass(frozen=True)
class GripperConfig:
    force: float | None = None  # N per finger; None: the RobotSpec's gripper force
    contact_force: float = 0.5  # N per pad for a pad to count as touching

    def __post_init__(self) -> None:
        require(self.force is None or self.force > 0, "force", "expected a positive force in newtons")
        require(self.contact_force >= 0, "contact_force", "expected a non-negative force in newtons")


class Grasp(NamedTuple):
    held: bool
    pads_touching: tuple[str, ...]
    pad_forces: tuple[float, ...]  # N, normal force of each pad on the target link


class GraspController:
    """Γ over one World's gripper."""

    def __init__(self, world: World, config: GripperConfig = GripperConfig()) -> None:
        spec = world.robot.spec
        if spec.gripper is None or not spec.gripper.pad_links:
            raise CipTampError(f"robot '{spec.name}' has no gripper with pad_links; Γ needs both")
        self.world, self.config = world, config
        self.pads = spec.gripper.pad_links
        self.force = spec.gripper.force if config.force is None else config.force
        self._closed: bool | None = None

    def command(self, gripper: float) -> None:
        """Close (``gripper > 0``) or open, with the configured force."""
        close = gripper > 0.0
        if close != self._closed:
            self.world.command_gripper(None if close else self.world.robot.spec.gripper.max_width, self.force)
            self._closed = close

    def reset(self) -> None:
        self._closed = None

    def grasp(self, obj: str, link: str) -> Grasp:
        """Is ``obj``'s ``link`` held between the pads?"""
        force = dict.fromkeys(self.pads, 0.0)
        for c in self.world.contacts(obj):
            if c.link == link and c.robot_link in force:
                force[c.robot_link] += c.force
        touching = tuple(pad for pad, f in force.items() if f >= self.config.contact_force and f > 0.0)
        return Grasp(len(touching) == len(self.pads), touching, tuple(force.values()))
