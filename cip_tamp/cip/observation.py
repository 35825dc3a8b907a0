"""The observation a CIP policy sees: one vector, the same in training and at plan time.

Why one function: a skill trained on one observation layout and executed on another fails silently,
so the learning environments and the executor both build it here (names in :data:`OBSERVATION_NAMES`):
arm joints q (7, rad) and q̇/10 (7), TCP position (3, m, robot base frame) and orientation (6: the
first two columns of R), gripper width (1, m), finger-pad taxels (2 × 3, N/40), the part's fraction of
travel (1; 0 closed, 1 open) and its joint velocity in travels/s (1), and the handle's position
relative to the TCP (3, m).
"""

from __future__ import annotations

import math

import numpy as np

from cip_tamp.control import opening
from cip_tamp.world import World

OBSERVATION_NAMES: tuple[str, ...] = (
    *(f"q{i}" for i in range(7)), *(f"dq{i}" for i in range(7)), "tcp_x", "tcp_y", "tcp_z",
    *(f"tcp_r{r}{c}" for c in range(2) for r in range(3)), "gripper_width",
    *(f"taxel_{f}{k}" for f in ("l", "r") for k in range(3)), "part_fraction", "part_velocity",
    "handle_dx", "handle_dy", "handle_dz",
)


def policy_observation(world: World, part: str) -> np.ndarray:
    """The observation vector for a policy acting on ``part`` (float32, ``OBSERVATION_NAMES`` order)."""
    obs = world.observe()
    pr = obs.proprio
    obj, pt = world.scene.part(part)
    q_part, dq_part = obs.parts[part]
    travel = abs(pt.open - pt.closed)
    sign = math.copysign(1.0, pt.open - pt.closed)
    handle = world.link_pose(obj.name, pt.handle_link).translation
    vec = np.concatenate([
        pr.q, np.clip(pr.dq, -10.0, 10.0) / 10.0, pr.X_WT.translation, pr.X_WT.rotation[:, :2].T.ravel(),
        [pr.gripper_width], obs.tactile.taxels.ravel()[:6] / 40.0,
        [opening(pt, q_part) / travel, sign * dq_part / travel],
        handle - pr.X_WT.translation,
    ])
    return vec.astype(np.float32)
