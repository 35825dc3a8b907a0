"""RobotSpec: everything about an arm that is data, loaded from ``domains/robots/<name>.yaml``.

Adding a robot is a new YAML file, not new code. Joint order everywhere in cip-tamp is the order of
``arm_joints`` here; simulator and pinocchio indices are mapped from joint *names*.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from cip_tamp.errors import UnknownNameError
from cip_tamp.paths import data_dir, resolve_resource
from cip_tamp.schema import load_yaml, require


@dataclass(frozen=True)
class JointLimits:
    """Per arm joint, in ``arm_joints`` order: position (rad), velocity (rad/s), torque (Nm)."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    torque: tuple[float, ...]
    acceleration: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.lower)
        for name in ("upper", "velocity", "torque"):
            require(len(getattr(self, name)) == n, name, f"expected {n} values like 'lower'")
        require(not self.acceleration or len(self.acceleration) == n, "acceleration", f"expected {n} values")
        for i, (lo, hi) in enumerate(zip(self.lower, self.upper)):
            require(lo < hi, f"upper[{i}]", f"joint range is inverted or empty ({lo} >= {hi})")
        for name in ("velocity", "torque", "acceleration"):
            for i, v in enumerate(getattr(self, name)):
                require(v > 0, f"{name}[{i}]", f"expected a positive number, got {v}")


@dataclass(frozen=True)
class GripperSpec:
    """A parallel gripper: its finger joints open to ``max_width`` in total and squeeze with ``force``."""

    finger_joints: tuple[str, ...]
    max_width: float
    force: float
    pad_links: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        require(len(self.finger_joints) >= 1, "finger_joints", "expected at least one finger joint")
        require(self.max_width > 0, "max_width", f"expected a positive width in metres, got {self.max_width}")
        require(self.force > 0, "force", f"expected a positive force in newtons, got {self.force}")
        require(
            not self.pad_links or len(self.pad_links) == len(self.finger_joints),
            "pad_links",
            "expected one pad link per finger joint",
        )


@dataclass(frozen=True)
class RobotSpec:
    """An arm described by data; ``source`` is the YAML it came from (for error messages)."""

    name: str
    urdf: str
    arm_joints: tuple[str, ...]
    tcp_frame: str
    limits: JointLimits
    home: tuple[float, ...]
    gripper: GripperSpec | None = None
    base_position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    disabled_collision_links: tuple[tuple[str, str], ...] = ()
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        n = len(self.arm_joints)
        require(n >= 1, "arm_joints", "expected at least one joint name")
        require(len(set(self.arm_joints)) == n, "arm_joints", "joint names must be distinct")
        require(len(self.limits.lower) == n, "limits.lower", f"expected {n} values, one per arm joint")
        require(len(self.home) == n, "home", f"expected {n} values, one per arm joint")
        for i, (q, lo, hi) in enumerate(zip(self.home, self.limits.lower, self.limits.upper)):
            require(lo <= q <= hi, f"home[{i}]", f"{q} is outside the joint range [{lo}, {hi}]")

    @property
    def dof(self) -> int:
        return len(self.arm_joints)

    @property
    def urdf_path(self) -> Path:
        base = Path(self.source).parent if self.source else None
        return resolve_resource(self.urdf, base)

    @property
    def finger_joints(self) -> tuple[str, ...]:
        return self.gripper.finger_joints if self.gripper else ()


def robots_dir() -> Path:
    return data_dir("domains") / "robots"


def available_robots() -> list[str]:
    return sorted(p.stem for p in robots_dir().glob("*.yaml"))


def load_robot_spec(name_or_path: str | Path) -> RobotSpec:
    """Load a robot by name (``panda``) or by path to its YAML."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = robots_dir() / f"{name_or_path}.yaml"
        if not path.exists():
            raise UnknownNameError("robot", str(name_or_path), available_robots())
    spec = load_yaml(RobotSpec, path)
    return RobotSpec(**{**spec.__dict__, "source": str(path)})
