"""Planner profiles: ``planner/<name>.yaml`` loaded into frozen, validated dataclasses.

Why profiles: the algorithm, its budgets and the collision resolution are tuning a user changes per
task (like MoveIt's ``ompl_planning.yaml``); code never hard-codes them, and a typo fails on load.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from cip_tamp.errors import UnknownNameError
from cip_tamp.motion.self_collision import SelfCollisionConfig
from cip_tamp.paths import data_dir
from cip_tamp.schema import load_yaml, require

Algorithm = Literal["RRTConnect", "RRT", "RRTstar", "InformedRRTstar", "PRM", "PRMstar", "BITstar"]


@dataclass(frozen=True)
class CollisionConfig:
    """``robot_margin`` grows the robot's hulls (PyBullet's URDF collision margin is 1 mm); ``padding``
    inflates obstacles (tracking error in execution); ``max_motion_between_checks`` is the largest
    distance any point of the robot may move between two checked states of a motion."""

    backend: Literal["coal", "fcl"] = "coal"
    robot_margin: float = 0.001
    padding: float = 0.005
    max_motion_between_checks: float = 0.005
    self_collision: SelfCollisionConfig = field(default_factory=SelfCollisionConfig)

    def __post_init__(self) -> None:
        require(0.0 <= self.robot_margin <= 0.02, "robot_margin", "expected 0-0.02 m")
        require(0.0 <= self.padding <= 0.05, "padding", "expected 0-0.05 m")
        require(0.0005 <= self.max_motion_between_checks <= 0.05, "max_motion_between_checks", "expected 0.0005-0.05 m")


@dataclass(frozen=True)
class TimingConfig:
    """Fractions of the robot's velocity and acceleration limits a trajectory may use."""

    velocity_scale: float = 0.5
    acceleration_scale: float = 0.5

    def __post_init__(self) -> None:
        for name in ("velocity_scale", "acceleration_scale"):
            require(0.0 < getattr(self, name) <= 1.0, name, "expected a fraction in (0, 1]")


@dataclass(frozen=True)
class ApproachConfig:
    """Head and tail geometry: back-off along the approach axis and the Cartesian step of the line."""

    pre_grasp_distance: float = 0.10
    # m: the shorter back-off a head falls back to when no pre-grasp at pre_grasp_distance is reachable (a
    # handle facing away from the arm, e.g. on a door swung wide open, puts it out of reach); 0: none
    short_pre_grasp_distance: float = 0.05
    retreat_distance: float = 0.10
    # m: shorter back-offs a blocked retreat falls back to, in order (the full one would drive a joint into
    # the limit margin or the wrist into a neighbouring open door); each must still clear the handle: the
    # retreat's end is checked free of everything, the hand then leaves by the transit; (): none
    short_retreat_distances: tuple[float, ...] = (0.05, 0.03)
    cartesian_step: float = 0.01
    max_joint_step: float = 0.2
    approach_axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        for name in ("pre_grasp_distance", "retreat_distance", "cartesian_step", "max_joint_step"):
            require(getattr(self, name) > 0, name, "expected a positive number")
        require(sum(a * a for a in self.approach_axis) > 0.5, "approach_axis", "expected a unit vector")
        require(self.short_pre_grasp_distance >= 0.0, "short_pre_grasp_distance", "expected 0 (none) or a distance")
        require(all(0.0 < d < self.retreat_distance for d in self.short_retreat_distances), "short_retreat_distances",
                "expected distances shorter than retreat_distance")

    @property
    def pre_grasp_distances(self) -> tuple[float, ...]:
        """The back-offs a head tries, in order: the full one, then the fallback if it is shorter."""
        short = self.short_pre_grasp_distance
        return (self.pre_grasp_distance,) + ((short,) if 0.0 < short < self.pre_grasp_distance else ())

    @property
    def retreat_distances(self) -> tuple[float, ...]:
        """The back-offs a retreat tries, in order: the full one, then the fallbacks."""
        return (self.retreat_distance, *self.short_retreat_distances)


@dataclass(frozen=True)
class PlannerProfile:
    """One motion-planning profile; ``range`` 0 lets OMPL choose the extension length.

    ``joint_limit_margin`` (rad) keeps planned configurations off the joint limits: control's safety
    envelope blocks any motion within its σ1 of a limit, so a plan that goes there is not followed."""

    algorithm: Algorithm = "RRTConnect"
    time_limit: float = 1.0
    range: float = 0.0
    try_direct: bool = True
    simplify: bool = True
    simplify_steps: int = 30
    ik_attempts: int = 4
    ik_restarts: int = 8
    ik_seeded_iterations: int = 150
    joint_limit_margin: float = 0.32
    collision: CollisionConfig = field(default_factory=CollisionConfig)
    timing: TimingConfig = field(default_factory=TimingConfig)
    approach: ApproachConfig = field(default_factory=ApproachConfig)
    description: str = ""

    def __post_init__(self) -> None:
        require(0.0 < self.time_limit <= 600.0, "time_limit", "expected 0-600 s")
        require(self.range >= 0.0, "range", "expected >= 0 (0: OMPL's default)")
        require(self.simplify_steps >= 0, "simplify_steps", "expected >= 0")
        require(self.ik_attempts >= 1, "ik_attempts", "expected at least 1")
        require(self.ik_restarts >= 1, "ik_restarts", "expected at least 1")
        require(self.ik_seeded_iterations >= 10, "ik_seeded_iterations", "expected at least 10")
        require(0.0 <= self.joint_limit_margin < 1.0, "joint_limit_margin", "expected 0-1 rad")


def profiles_dir() -> Path:
    return data_dir("planner")


def available_profiles() -> list[str]:
    return sorted(p.stem for p in profiles_dir().glob("*.yaml"))


def load_profile(name_or_path: str | Path = "default") -> PlannerProfile:
    """A profile by name (``default``) or by path to its YAML."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = profiles_dir() / f"{name_or_path}.yaml"
        if not path.exists():
            raise UnknownNameError("planner profile", str(name_or_path), available_profiles())
    return load_yaml(PlannerProfile, path)
