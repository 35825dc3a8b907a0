"""The 13-D action every CIP policy acts through, and its mapping to an OSC target.

Layout of ``a ∈ [−1, 1]¹³``: Δ position (3), Δ orientation as a world-frame axis-angle (3),
diagonal position stiffness (3), diagonal rotation stiffness (3), gripper (1; > 0 closes).

Why deltas from the *measured* TCP pose (robosuite's convention, which the paper's reference code
uses): with a zero action the arm holds still in free space and yields to contact instead of winding
up an ever-growing error against a door that does not move. Stiffness is an acceleration gain
(1/s²): the OSC multiplies it by Λ, so one ``k_max`` fits position and rotation alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.errors import CipTampError
from cip_tamp.schema import require

ACTION_DIM = 13


class ActionError(CipTampError):
    """An action of the wrong shape or with non-finite values."""


@dataclass(frozen=True)
class ActionConfig:
    """Scales of the 13-D action (the paper's defaults)."""

    max_translation: float = 0.025  # m per control step
    max_rotation: float = 0.25  # rad per control step
    max_stiffness: float = 300.0  # 1/s², position and rotation

    def __post_init__(self) -> None:
        for name in ("max_translation", "max_rotation", "max_stiffness"):
            require(getattr(self, name) > 0, name, "expected a positive number")


class OSCTarget(NamedTuple):
    """What the OSC holds between policy steps: a TCP pose, diagonal gains, a gripper command."""

    X_WD: pin.SE3  # desired TCP pose in the world
    stiffness: np.ndarray  # (6,) diagonal [position; rotation] stiffness, 1/s²
    gripper: float  # in [-1, 1]; > 0 closes

    @property
    def kp(self) -> np.ndarray:
        return self.stiffness[:3]

    @property
    def kr(self) -> np.ndarray:
        return self.stiffness[3:]


def _checked(action: np.ndarray) -> np.ndarray:
    a = np.asarray(action, dtype=float)
    if a.shape != (ACTION_DIM,):
        raise ActionError(f"expected an action of shape ({ACTION_DIM},), got {a.shape}")
    if not np.isfinite(a).all():
        raise ActionError(f"action has non-finite entries at {np.flatnonzero(~np.isfinite(a)).tolist()}")
    return np.minimum(np.maximum(a, -1.0), 1.0)  # np.clip's values, without its dispatch overhead


def decode_action(action: np.ndarray, X_WT: pin.SE3, config: ActionConfig = ActionConfig()) -> OSCTarget:
    """Map an action (clipped to [−1, 1]) at measured TCP pose ``X_WT`` to the target the OSC holds."""
    a = _checked(action)
    p_d = X_WT.translation + config.max_translation * a[0:3]
    R_d = np.dot(pin.exp3(config.max_rotation * a[3:6]), X_WT.rotation)
    stiffness = 0.5 * (a[6:12] + 1.0) * config.max_stiffness
    return OSCTarget(pin.SE3(R_d, p_d), stiffness, float(a[12]))


def encode_action(
    X_WT: pin.SE3,
    X_WD: pin.SE3,
    kp: np.ndarray,
    kr: np.ndarray,
    gripper: float,
    config: ActionConfig = ActionConfig(),
) -> np.ndarray:
    """The inverse of :func:`decode_action` (for scripted experts).

    A step beyond the scales is shortened along its own direction (not clipped per axis, which
    would bend it), so the arm still heads straight at ``X_WD``.
    """
    dp = _shorten((X_WD.translation - X_WT.translation) / config.max_translation)
    dr = _shorten(pin.log3(X_WD.rotation @ X_WT.rotation.T) / config.max_rotation)
    k = 2.0 * np.concatenate([kp, kr]) / config.max_stiffness - 1.0
    return np.clip(np.concatenate([dp, dr, k, [gripper]]), -1.0, 1.0)


def _shorten(v: np.ndarray) -> np.ndarray:
    largest = float(np.max(np.abs(v)))
    return v / largest if largest > 1.0 else v
