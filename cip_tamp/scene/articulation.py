"""A small articulation model: links with primitive shapes, joints, forward kinematics.

Why a model of our own instead of only a URDF string: the simulator loads the URDF generated from it,
while the motion-planning layer (python-fcl) builds its collision geometry from the *same* shapes and
:func:`link_poses`, so the two can never disagree. Poses are ``pinocchio.SE3`` with monogram names
(``X_OL``: link L in object frame O); a link's frame is its parent joint's frame (URDF convention).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin

from cip_tamp.errors import UnknownNameError


def pose(xyz: tuple[float, float, float] = (0.0, 0.0, 0.0), rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> pin.SE3:
    """An SE3 from a translation and roll-pitch-yaw (URDF order: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    return pin.SE3(pin.utils.rpyToMatrix(*rpy), np.asarray(xyz, dtype=float))


@dataclass(frozen=True)
class Box:
    size: tuple[float, float, float]

    @property
    def volume(self) -> float:
        return float(np.prod(self.size))

    def surface_distance(self, p_S: np.ndarray) -> np.ndarray:
        """Unsigned distance of points (N, 3) in the shape frame to the surface (checks point clouds)."""
        q = np.abs(p_S) - np.asarray(self.size) / 2
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return np.abs(outside + np.minimum(q.max(axis=1), 0.0))


@dataclass(frozen=True)
class Cylinder:
    """Axis along the shape frame's z (URDF convention)."""

    radius: float
    length: float

    @property
    def volume(self) -> float:
        return float(np.pi * self.radius**2 * self.length)

    def surface_distance(self, p_S: np.ndarray) -> np.ndarray:
        """Unsigned distance of points (N, 3) in the shape frame to the surface."""
        q = np.stack([np.linalg.norm(p_S[:, :2], axis=1) - self.radius, np.abs(p_S[:, 2]) - self.length / 2], 1)
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return np.abs(outside + np.minimum(q.max(axis=1), 0.0))


Geometry = Box | Cylinder


@dataclass(frozen=True)
class Shape:
    """One primitive, used both as visual and collision geometry, at ``X_LS`` in its link frame."""

    geometry: Geometry
    X_LS: pin.SE3
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)


@dataclass(frozen=True)
class Link:
    name: str
    shapes: tuple[Shape, ...]
    mass: float

    def surface_distance(self, X_WL: pin.SE3, p_W: np.ndarray) -> np.ndarray:
        """Distance of world points to the nearest surface of this link's shapes posed at ``X_WL``."""
        per_shape = []
        for s in self.shapes:
            X_SW = (X_WL * s.X_LS).inverse()
            per_shape.append(s.geometry.surface_distance(p_W @ X_SW.rotation.T + X_SW.translation))
        return np.min(per_shape, axis=0)

    def inertia(self) -> pin.Inertia:
        """Spatial inertia in the link frame, mass spread over the shapes by volume (uniform density)."""
        total = sum(s.geometry.volume for s in self.shapes)
        inertia = pin.Inertia.Zero()
        for s in self.shapes:
            m = self.mass * s.geometry.volume / total
            g = s.geometry
            local = (pin.Inertia.FromBox(m, *g.size) if isinstance(g, Box)
                     else pin.Inertia.FromCylinder(m, g.radius, g.length))
            inertia += s.X_LS.act(local)
        return inertia


JointType = Literal["revolute", "prismatic", "fixed"]


@dataclass(frozen=True)
class Joint:
    """``X_PJ``: the joint frame (= child link frame at q = 0) in the parent link frame."""

    name: str
    type: JointType
    parent: str
    child: str
    X_PJ: pin.SE3
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0
    damping: float = 0.0
    friction: float = 0.0
    effort: float = 100.0
    velocity: float = 2.0

    def motion(self, q: float) -> pin.SE3:
        """Child frame relative to the joint frame at position ``q``."""
        axis = np.asarray(self.axis, dtype=float)
        if self.type == "revolute":
            return pin.SE3(pin.AngleAxis(q, axis).matrix(), np.zeros(3))
        if self.type == "prismatic":
            return pin.SE3(np.eye(3), q * axis)
        return pin.SE3.Identity()


@dataclass(frozen=True)
class Catch:
    """A magnetic catch: within ``angle`` (rad) of closed, a holding torque/force of up to ``strength``."""

    angle: float
    strength: float


@dataclass(frozen=True)
class Part:
    """A named articulated part (PDDL object, e.g. ``door1``): its joint, moving link and handle link.

    ``closed`` and ``open`` are the joint positions at the two ends of travel, so the open direction is
    ``sign(open - closed)`` and :meth:`opening` is the fraction of travel a predicate can threshold.
    """

    name: str
    joint: str
    link: str
    handle_link: str
    closed: float
    open: float
    catch: Catch | None = None

    def opening(self, q: float) -> float:
        return (q - self.closed) / (self.open - self.closed)


@dataclass(frozen=True)
class Articulation:
    """A tree of links rooted at ``links[0]``; joints are listed parents first."""

    name: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    parts: tuple[Part, ...] = ()
    collide_pairs: tuple[tuple[str, str], ...] = ()  # link pairs of this body that must collide

    def link(self, name: str) -> Link:
        for link in self.links:
            if link.name == name:
                return link
        raise UnknownNameError("link", name, [lk.name for lk in self.links])

    def joint(self, name: str) -> Joint:
        for joint in self.joints:
            if joint.name == name:
                return joint
        raise UnknownNameError("joint", name, [j.name for j in self.joints])

    def part(self, name: str) -> Part:
        for part in self.parts:
            if part.name == name:
                return part
        raise UnknownNameError("part", name, [p.name for p in self.parts])

    @property
    def root(self) -> str:
        return self.links[0].name

    @property
    def movable_joints(self) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.type != "fixed")

    def link_poses(self, q: Mapping[str, float] | None = None, X_WO: pin.SE3 | None = None) -> dict[str, pin.SE3]:
        """World pose ``X_WL`` of every link for joint positions ``q`` (missing joints at 0)."""
        q = q or {}
        unknown = set(q) - {j.name for j in self.movable_joints}
        if unknown:
            raise UnknownNameError("joint", min(unknown), [j.name for j in self.movable_joints])
        poses = {self.root: X_WO if X_WO is not None else pin.SE3.Identity()}
        for j in self.joints:
            poses[j.child] = poses[j.parent] * j.X_PJ * j.motion(q.get(j.name, 0.0))
        return poses

    def subtree(self, link: str) -> tuple[str, ...]:
        """``link`` and every link below it."""
        names = [link]
        for j in self.joints:
            if j.parent in names:
                names.append(j.child)
        return tuple(names)
