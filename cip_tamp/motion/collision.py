"""What every collision backend offers, and the obstacle description they are built from.

Why a protocol: the planner, the motion validator and the tests ask one question -- is this arm
configuration free? -- and must not care whether coal (through pinocchio) or python-fcl answers it.
Both backends are built from the same robot hulls, the same disabled pairs and the same obstacles.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

from cip_tamp.motion.robot_geometry import RobotHull
from cip_tamp.scene import Box, Cylinder


@dataclass(frozen=True)
class Obstacle:
    """One primitive of the environment; ``owner`` is the scene link it moves with (``object/link``)."""

    name: str
    owner: str
    geometry: Box | Cylinder
    X_WS: pin.SE3


class CollisionChecker(Protocol):
    """Collision queries on arm joint vectors (``spec.arm_joints`` order, fingers at a fixed width)."""

    checks: int  # configurations checked so far (for throughput figures)

    def in_collision(self, q: np.ndarray) -> bool: ...

    def any_in_collision(self, Q: np.ndarray) -> bool:
        """True if any row of ``Q`` collides; stops at the first one found, in row order."""
        ...

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Every colliding (geometry, geometry) pair at ``q``: the evidence a failure carries."""
        ...

    def set_obstacle_poses(self, poses: Mapping[str, pin.SE3]) -> None:
        """Move obstacles (by name) to new world poses, e.g. after a door moved."""
        ...


def robot_pairs(hulls: Sequence[RobotHull], disabled: frozenset[tuple[str, str]]) -> list[tuple[int, int]]:
    """Index pairs of robot hulls to check: every pair of distinct links not in ``disabled``."""
    pairs = []
    for i, a in enumerate(hulls):
        for j in range(i + 1, len(hulls)):
            b = hulls[j]
            if a.link != b.link and (a.link, b.link) not in disabled and (b.link, a.link) not in disabled:
                pairs.append((i, j))
    return pairs
