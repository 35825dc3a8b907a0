"""Single-joint mechanisms on a fixed base: a slide knob on a prismatic track, a lever on a hinge.

Same object-frame convention as the cabinet (x away from the robot, z up, origin at the base's
bottom-front centre). The slide moves along +y (to the robot's left); the lever tips towards the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from cip_tamp.scene.articulation import Articulation, Box, Joint, Link, Part, Shape, pose
from cip_tamp.scene.cabinet import PANEL, WOOD
from cip_tamp.scene.handles import GripAxis, HandleSpec, grip_rotation, handle_link
from cip_tamp.scene.params import Value, check_positive, check_value, value
from cip_tamp.schema import require


@dataclass(frozen=True)
class SlideSpec:
    name: str
    handle: HandleSpec
    track_length: Value = 0.40
    track_width: Value = 0.08
    track_height: Value = 0.15  # the track's top surface above the base frame
    carriage: Value = 0.06  # carriage block side
    travel: Value = 0.20  # joint range [0, travel]
    mass: Value = 0.5
    damping: Value = 2.0
    friction: Value = 1.0  # N

    def __post_init__(self) -> None:
        check_positive(self, "track_length", "track_width", "track_height", "carriage", "travel", "mass")
        check_value(self.damping, "damping", strict=False)
        check_value(self.friction, "friction", strict=False)

    def part_names(self) -> tuple[str, ...]:
        return (self.name,)


@dataclass(frozen=True)
class LeverSpec:
    name: str
    handle: HandleSpec
    grip: GripAxis = "horizontal"
    base_size: Value = 0.12
    base_height: Value = 0.15
    arm_length: Value = 0.20
    arm_width: Value = 0.03
    range_deg: tuple[float, float] = (0.0, 60.0)
    mass: Value = 0.4
    damping: Value = 0.2
    friction: Value = 0.2  # Nm

    def __post_init__(self) -> None:
        check_positive(self, "base_size", "base_height", "arm_length", "arm_width", "mass")
        a, b = self.range_deg
        require(a < b, "range_deg", f"joint range is inverted or empty ([{a}, {b}]); expected [rest, pulled]")
        check_value(self.damping, "damping", strict=False)
        check_value(self.friction, "friction", strict=False)

    def part_names(self) -> tuple[str, ...]:
        return (self.name,)


def build_slide(name: str, spec: SlideSpec) -> Articulation:
    L, W, H, c, T = (value(v) for v in (spec.track_length, spec.track_width, spec.track_height,
                                        spec.carriage, spec.travel))
    base = Link(name, (Shape(Box((W, L, H)), pose((W / 2, 0, H / 2)), WOOD),), 5.0)
    carriage = Link(spec.name, (Shape(Box((c, c, c / 2)), pose((0, 0, c / 4)), PANEL),), value(spec.mass))
    handle = handle_link(f"{spec.name}_handle", spec.handle)
    slide = Joint(f"{spec.name}_slide", "prismatic", name, spec.name, pose((W / 2, -T / 2, H)),
                  axis=(0.0, 1.0, 0.0), lower=0.0, upper=T, damping=value(spec.damping), friction=value(spec.friction))
    # a vertical knob standing on the carriage: handle frame x (towards its surface) points down
    mount = Joint(f"{spec.name}_handle_mount", "fixed", spec.name, handle.name,
                  pose((0, 0, c / 2 + value(spec.handle.standoff)), (0.0, math.pi / 2, 0.0)))
    part = Part(spec.name, slide.name, carriage.name, handle.name, 0.0, T)
    return Articulation(name, (base, carriage, handle), (slide, mount), (part,))


def build_lever(name: str, spec: LeverSpec) -> Articulation:
    b, bh, L, a = (value(v) for v in (spec.base_size, spec.base_height, spec.arm_length, spec.arm_width))
    base = Link(name, (Shape(Box((b, b, bh)), pose((b / 2, 0, bh / 2)), WOOD),), 5.0)
    arm = Link(spec.name, (Shape(Box((a, a, L)), pose((0, 0, L / 2)), PANEL),), value(spec.mass))
    handle = handle_link(f"{spec.name}_handle", spec.handle)
    lower, upper = (math.radians(v) for v in spec.range_deg)
    hinge = Joint(f"{spec.name}_hinge", "revolute", name, spec.name, pose((b / 2, 0, bh)), axis=(0.0, -1.0, 0.0),
                  lower=lower, upper=upper, damping=value(spec.damping), friction=value(spec.friction))
    # the grip near the arm's top, its posts reaching back to the arm's front face
    mount = Joint(f"{spec.name}_handle_mount", "fixed", spec.name, handle.name,
                  pose((-a / 2 - value(spec.handle.standoff), 0, L - value(spec.handle.length) / 2),
                       grip_rotation(spec.grip)))
    part = Part(spec.name, hinge.name, arm.name, handle.name, lower, upper)
    return Articulation(name, (base, arm, handle), (hinge, mount), (part,))
