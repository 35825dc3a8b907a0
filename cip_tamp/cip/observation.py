"""The observation a CIP policy sees: one vector, the same in training and at plan time.

Why one function: a skill trained on one observation layout and executed on another fails silently,
so the learning environments and the executor both build it here (names in :data:`OBSERVATION_NAMES`):
arm joints q (7, rad) and q̇/10 (7), TCP position (3, m) and orientation (6: the first two columns of R),
gripper width (1, m), finger-pad taxels (2 × 3, N/40), the part's fraction of travel (1; 0 closed, 1 open)
and its joint velocity in travels/s (1), and the handle's position relative to the TCP (3, m).

Read in one of two frames (:class:`ObservationReading`, recorded in the skill file's ``observation``):
``base``, the robot base's (every skill before frames), or ``part``, the part's own frame mirrored for
its handedness (:mod:`cip_tamp.scene.part_frame`): the TCP pose and the handle offset are expressed in
it, and a mirrored hand swaps its two finger pads. Joint angles have no mirror image (the arm is not
symmetric about a door's plane), so a reading may leave q and q̇ out (:func:`observation_names`): it
keeps the entries its ``names`` list, in :data:`OBSERVATION_NAMES` order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cip_tamp.cip.spec import OBSERVATION_FRAMES, ObservationFrame, ObservationSpace
from cip_tamp.control import opening
from cip_tamp.errors import CipTampError
from cip_tamp.scene.part_frame import PartFrame, part_frame
from cip_tamp.world import World

JOINT_NAMES: tuple[str, ...] = (*(f"q{i}" for i in range(7)), *(f"dq{i}" for i in range(7)))
OBSERVATION_NAMES: tuple[str, ...] = (
    *JOINT_NAMES, "tcp_x", "tcp_y", "tcp_z",
    *(f"tcp_r{r}{c}" for c in range(2) for r in range(3)), "gripper_width",
    *(f"taxel_{f}{k}" for f in ("l", "r") for k in range(3)), "part_fraction", "part_velocity",
    "handle_dx", "handle_dy", "handle_dz",
)


def observation_names(joints: bool = True) -> tuple[str, ...]:
    """The full layout, or without the arm's joint angles and velocities."""
    return OBSERVATION_NAMES if joints else tuple(n for n in OBSERVATION_NAMES if n not in JOINT_NAMES)


@dataclass(frozen=True)
class ObservationReading:
    """Which frame the observation is read in and which of its entries a policy sees."""

    frame: ObservationFrame = "base"
    names: tuple[str, ...] = OBSERVATION_NAMES

    def __post_init__(self) -> None:
        if self.frame not in OBSERVATION_FRAMES:
            raise CipTampError(f"unknown observation frame {self.frame!r}; expected one of "
                               f"{', '.join(OBSERVATION_FRAMES)}")
        unknown = [n for n in self.names if n not in OBSERVATION_NAMES]
        if unknown or list(self.names) != [n for n in OBSERVATION_NAMES if n in self.names]:
            raise CipTampError(f"observation names {unknown or list(self.names)} are not entries of this "
                               f"cip-tamp's observation, in its order ({', '.join(OBSERVATION_NAMES)})")

    @property
    def dim(self) -> int:
        return len(self.names)

    def select(self, full: np.ndarray) -> np.ndarray:
        return full if self.names == OBSERVATION_NAMES else full[[OBSERVATION_NAMES.index(n) for n in self.names]]


BASE_READING = ObservationReading()  # the layout and frame of every skill before frames


def reading_of(space: ObservationSpace) -> ObservationReading:
    """How to build the observation a skill file's ``observation`` describes. A base-frame file whose
    names are not a layout of ours (a user's own CIP) keeps the reading every file had before frames:
    the full vector. Raises :class:`CipTampError` for a part-frame file with names we do not build."""
    if space.frame == "base" and space.names == OBSERVATION_NAMES:
        return BASE_READING
    try:
        return ObservationReading(space.frame, space.names)
    except CipTampError:
        if space.frame == "base":
            return BASE_READING
        raise


def observed_part_frame(world: World, part: str) -> PartFrame:
    """The frame of ``part`` in ``world``'s scene (fixed: computed with the part closed)."""
    return part_frame(*world.scene.part(part))


def policy_observation(world: World, part: str, reading: ObservationReading = BASE_READING,
                       frame: PartFrame | None = None) -> np.ndarray:
    """The observation vector for a policy acting on ``part`` (float32, ``reading.names`` order);
    ``frame``: the part's frame if the caller keeps it (else computed here, for the part frame only)."""
    obs = world.observe()
    pr = obs.proprio
    obj, pt = world.scene.part(part)
    q_part, dq_part = obs.parts[part]
    travel = abs(pt.open - pt.closed)
    sign = math.copysign(1.0, pt.open - pt.closed)
    handle = world.link_pose(obj.name, pt.handle_link).translation
    p, R, offset = pr.X_WT.translation, pr.X_WT.rotation, handle - pr.X_WT.translation
    taxels = obs.tactile.taxels
    if reading.frame == "part":
        frame = frame or part_frame(obj, pt)
        p, R, offset = frame.point(p), frame.rotation(R), frame.vector(offset)
        if frame.handedness < 0:  # the mirror swaps the hand's y: the fingers trade places
            taxels = taxels[::-1]
    vec = np.concatenate([
        pr.q, np.clip(pr.dq, -10.0, 10.0) / 10.0, p, R[:, :2].T.ravel(),
        [pr.gripper_width], taxels.ravel()[:6] / 40.0,
        [opening(pt, q_part) / travel, sign * dq_part / travel],
        offset,
    ])
    return reading.select(vec).astype(np.float32)
