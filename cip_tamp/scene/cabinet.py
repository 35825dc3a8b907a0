"""A cabinet: an open-front carcass with an optional hinged door and an optional drawer inside.

Object frame O: origin at the bottom centre of the carcass front, x pointing *into* the cabinet (the
way a robot in front of it looks), z up. So yaw 0 faces a robot standing at -x; the door hangs in
front of the carcass (x < 0) hinged at an outer front corner, the drawer slides out along -x.
With both present the drawer's front is recessed so its handle stops ``gap`` behind the closed door,
and the door and drawer subtrees are declared to collide: the closed door blocks the drawer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from cip_tamp.scene.articulation import Articulation, Box, Catch, Joint, Link, Part, Shape, pose
from cip_tamp.scene.handles import GripAxis, HandleSpec, grip_rotation, handle_link
from cip_tamp.scene.params import CHOICE, Value, check_positive, check_value, hi, lo, value
from cip_tamp.schema import require

HINGES = ("left", "right")  # seen from the front
WOOD = (0.62, 0.45, 0.3, 1.0)
PANEL = (0.8, 0.8, 0.75, 1.0)


@dataclass(frozen=True)
class CatchSpec:
    angle_deg: float = 3.0  # the catch acts while the door is within this angle of closed
    torque: float = 10.0  # holding torque (Nm)

    def __post_init__(self) -> None:
        check_value(self.angle_deg, "angle_deg")
        check_value(self.torque, "torque")


@dataclass(frozen=True)
class DoorSpec:
    name: str
    # seen from the front (the robot): left = +y of the object frame; a list (e.g. [left, right]) is a
    # choice drawn per seed, so one training domain holds both sides (a left door mirrors a right one)
    hinge: str | tuple[str, ...] = field(metadata=CHOICE)  # checked here: one clear line for a wrong side
    handle: HandleSpec
    width: Value = 0.33
    height: Value = 0.33
    thickness: Value = 0.02
    mass: Value = 2.0
    range_deg: tuple[float, float] = (0.0, 105.0)
    handle_height: Value = 0.22  # handle centre above the door's bottom edge
    handle_inset: Value = 0.04  # handle axis from the door's free edge
    damping: Value = 0.2
    friction: Value = 0.1  # Nm
    catch: CatchSpec | None = None

    def __post_init__(self) -> None:
        sides = self.hinge if isinstance(self.hinge, tuple) else (self.hinge,)
        require(len(sides) >= 1 and len(set(sides)) == len(sides) and set(sides) <= set(HINGES), "hinge",
                f"expected left, right or a list of distinct sides to draw one from per seed (e.g. [left, right]), "
                f"got {self.hinge if isinstance(self.hinge, str) else list(self.hinge)}")
        check_positive(self, "width", "height", "thickness", "mass", "handle_height", "handle_inset")
        a, b = self.range_deg
        require(a < b, "range_deg", f"joint range is inverted or empty ([{a}, {b}]); expected [closed, open]")
        require(hi(self.handle_height) < lo(self.height), "handle_height", "must lie below the door's height")
        check_value(self.damping, "damping", strict=False)
        check_value(self.friction, "friction", strict=False)


@dataclass(frozen=True)
class DrawerSpec:
    name: str
    handle: HandleSpec
    grip: GripAxis = "horizontal"  # direction of the handle's grip axis
    width: Value = 0.20
    height: Value = 0.14
    depth: Value = 0.25
    travel: Value = 0.25  # joint range [0, travel] (m)
    elevation: Value = 0.0  # drawer bottom above the carcass floor
    mass: Value = 1.0
    panel: Value = 0.012  # wall thickness of the drawer box
    gap: Value = 0.007  # handle tip to the closed door's inner face
    damping: Value = 2.0
    friction: Value = 1.0  # N

    def __post_init__(self) -> None:
        check_positive(self, "width", "height", "depth", "travel", "mass", "panel", "gap")
        check_value(self.elevation, "elevation", strict=False)
        check_value(self.damping, "damping", strict=False)
        check_value(self.friction, "friction", strict=False)

    @property
    def recess(self) -> float:
        """How far the drawer front sits behind the carcass front."""
        return self.handle.reach + value(self.gap)


@dataclass(frozen=True)
class CabinetSpec:
    """Inside dimensions of the carcass; walls of ``wall`` thickness around them (open front)."""

    width: Value = 0.30
    height: Value = 0.30
    depth: Value = 0.35
    wall: Value = 0.015
    mass: Value = 10.0
    door: DoorSpec | None = None
    drawer: DrawerSpec | None = None

    def __post_init__(self) -> None:
        check_positive(self, "width", "height", "depth", "wall", "mass")
        require(self.door is not None or self.drawer is not None, "door", "a cabinet needs a door or a drawer")
        d = self.drawer
        if d is not None:
            require(hi(d.width) < lo(self.width), "drawer.width", "must be smaller than the cabinet's inside width")
            require(hi(d.elevation) + hi(d.height) < lo(self.height), "drawer.height",
                    "drawer (elevation + height) must fit inside the cabinet's height")
            recess = hi(d.handle.standoff) + hi(d.handle.thickness) / 2 + hi(d.gap)
            require(recess + hi(d.depth) <= lo(self.depth), "drawer.depth",
                    f"drawer depth + front recess ({recess:.3f} m) must fit inside the cabinet's depth")
            require(hi(d.travel) < lo(d.depth), "drawer.travel", "must be shorter than the drawer's depth")

    def part_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in (self.door, self.drawer) if p is not None)


def _carcass(name: str, w: float, h: float, d: float, t: float, mass: float) -> Link:
    W, H, D = w + 2 * t, h + 2 * t, d + t
    walls = (
        (Box((D, W, t)), (D / 2, 0, t / 2)),
        (Box((D, W, t)), (D / 2, 0, H - t / 2)),
        (Box((D, t, h)), (D / 2, W / 2 - t / 2, t + h / 2)),
        (Box((D, t, h)), (D / 2, -W / 2 + t / 2, t + h / 2)),
        (Box((t, w, h)), (D - t / 2, 0, t + h / 2)),
    )
    return Link(name, tuple(Shape(g, pose(xyz), WOOD) for g, xyz in walls), mass)


def _door(spec: DoorSpec, parent: str, outer_width: float) -> tuple[list[Link], list[Joint], Part]:
    require(isinstance(spec.hinge, str), "hinge", "unresolved hinge choice; call resolve() first")
    s = 1.0 if spec.hinge == "left" else -1.0  # +y side hinge
    w, h, t = value(spec.width), value(spec.height), value(spec.thickness)
    panel = Link(spec.name, (Shape(Box((t, w, h)), pose((t / 2, -s * w / 2, h / 2)), PANEL),), value(spec.mass))
    handle = handle_link(f"{spec.name}_handle", spec.handle)
    lower, upper = (math.radians(a) for a in spec.range_deg)
    hinge = Joint(f"{spec.name}_hinge", "revolute", parent, spec.name, pose((-t, s * outer_width / 2, 0.0)),
                  axis=(0.0, 0.0, -s), lower=lower, upper=upper, damping=value(spec.damping), friction=value(spec.friction))
    mount = Joint(f"{spec.name}_handle_mount", "fixed", spec.name, handle.name,
                  pose((-value(spec.handle.standoff), -s * (w - value(spec.handle_inset)),
                        value(spec.handle_height))))
    catch = Catch(math.radians(spec.catch.angle_deg), spec.catch.torque) if spec.catch else None
    return [panel, handle], [hinge, mount], Part(spec.name, hinge.name, panel.name, handle.name, lower, upper, catch)


def _drawer(spec: DrawerSpec, parent: str, floor: float) -> tuple[list[Link], list[Joint], Part]:
    w, h, d, p = value(spec.width), value(spec.height), value(spec.depth), value(spec.panel)
    boxes = (
        (Box((p, w, h)), (p / 2, 0, h / 2)),
        (Box((d, w, p)), (d / 2, 0, p / 2)),
        (Box((d, p, h)), (d / 2, w / 2 - p / 2, h / 2)),
        (Box((d, p, h)), (d / 2, -w / 2 + p / 2, h / 2)),
        (Box((p, w, h)), (d - p / 2, 0, h / 2)),
    )
    tray = Link(spec.name, tuple(Shape(g, pose(xyz), PANEL) for g, xyz in boxes), value(spec.mass))
    handle = handle_link(f"{spec.name}_handle", spec.handle)
    slide = Joint(f"{spec.name}_slide", "prismatic", parent, spec.name,
                  pose((spec.recess, 0.0, floor + value(spec.elevation))), axis=(-1.0, 0.0, 0.0),
                  lower=0.0, upper=value(spec.travel), damping=value(spec.damping), friction=value(spec.friction))
    mount = Joint(f"{spec.name}_handle_mount", "fixed", spec.name, handle.name,
                  pose((-value(spec.handle.standoff), 0.0, h / 2), grip_rotation(spec.grip)))
    return [tray, handle], [slide, mount], Part(spec.name, slide.name, tray.name, handle.name, 0.0, value(spec.travel))


def build_cabinet(name: str, spec: CabinetSpec) -> Articulation:
    """The articulation of a resolved (no ranges left) cabinet spec."""
    w, h, d, t = (value(v) for v in (spec.width, spec.height, spec.depth, spec.wall))
    links, joints, parts = [_carcass(name, w, h, d, t, value(spec.mass))], [], []
    for built in ((_door(spec.door, name, w + 2 * t),) if spec.door else ()) + (
            (_drawer(spec.drawer, name, t),) if spec.drawer else ()):
        links += built[0]
        joints += built[1]
        parts.append(built[2])
    art = Articulation(name, tuple(links), tuple(joints), tuple(parts))
    if spec.door and spec.drawer:
        pairs = tuple((a, b) for a in art.subtree(spec.door.name) for b in art.subtree(spec.drawer.name))
        art = Articulation(name, art.links, art.joints, art.parts, pairs)
    return art
