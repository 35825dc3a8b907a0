"""Handles: a bar (round, cylinder) or box (square, cannot spin in the grip) on two posts.

Why one builder: door, drawer, slide and lever handles differ only in where they are mounted. In the
handle frame the grip axis is z and the mounting surface lies at x = +standoff.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from cip_tamp.scene.articulation import Box, Cylinder, Link, Shape, pose
from cip_tamp.scene.params import Value, check_positive, value

HANDLE_RGBA = (0.85, 0.55, 0.1, 1.0)
GripAxis = Literal["horizontal", "vertical"]


def grip_rotation(axis: GripAxis) -> tuple[float, float, float]:
    """Mounting rpy for a handle on a front face (handle x into the face): vertical keeps the grip
    axis on z; horizontal turns it onto the face's y."""
    return (math.pi / 2, 0.0, 0.0) if axis == "horizontal" else (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class HandleSpec:
    shape: Literal["bar", "box"] = "bar"
    thickness: Value = 0.02  # bar diameter or box side (m)
    length: Value = 0.10  # along the grip axis (m)
    standoff: Value = 0.035  # grip axis to mounting surface (m)
    mass: Value = 0.1

    def __post_init__(self) -> None:
        check_positive(self, "thickness", "length", "standoff", "mass")

    @property
    def reach(self) -> float:
        """How far the handle sticks out of its surface."""
        return value(self.standoff) + value(self.thickness) / 2


def handle_link(name: str, spec: HandleSpec) -> Link:
    t, length, s = value(spec.thickness), value(spec.length), value(spec.standoff)
    grip = Cylinder(t / 2, length) if spec.shape == "bar" else Box((t, t, length))
    post = Box((s, 0.8 * t, 0.8 * t))
    z_post = length / 2 - 0.4 * t
    shapes = (
        Shape(grip, pose(), HANDLE_RGBA),
        Shape(post, pose((s / 2, 0.0, z_post)), HANDLE_RGBA),
        Shape(post, pose((s / 2, 0.0, -z_post)), HANDLE_RGBA),
    )
    return Link(name, shapes, value(spec.mass))
