"""The 13-D action every CIP policy acts through, and its mapping to an OSC target.

Layout of ``a ∈ [−1, 1]¹³``: Δ position (3), Δ orientation as an axis-angle (3), diagonal position
stiffness (3), diagonal rotation stiffness (3), gripper (1; > 0 closes) -- ``ACTION_NAMES`` -- read as its
:class:`~cip_tamp.action_config.ActionConfig` says: stiffness from ``min_stiffness`` at −1 to
``max_stiffness`` at +1, the first twelve entries in an :data:`ActionFrame`, ``"world"`` (the robot
base's axes), ``"tcp"`` (the hand's own axes at the measured pose, stiffness included: its diagonal
then lies along the hand's axes, a full matrix in the world) or ``"grip"`` (the hand's axes,
``mirrored``: turned half a turn about the approach axis, when the execution's grasp has the hand's x
axis pointing down the bar; :func:`grip_mirrored`) or ``"part"`` (the axes of the part the skill acts on,
:mod:`cip_tamp.scene.part_frame`, mirrored for a left-hinged door: ``part_axes`` A = R_WP M^h, so a
displacement is A Δp and an axis-angle det(A) A ω in the world, and the stiffness diagonal lies along A).

Why a TCP frame: holding a handle, the hand turns with it, so an action that pulls along the hand's
approach axis and is stiff along it stays the right action through a whole door swing, and is the
same action from every grasp; in world axes it has to be recomputed from the hand's orientation at
every step. Learned skills record the reading they were trained with (``SkillSpec.action.config``).

Why the grip frame: a parallel-jaw hand is symmetric under half a turn about its approach axis, so a
bar can be held with either wrist roll and the two grasps put the hand in the same place; in the
hand's own axes the same world motion is then an action with Δx, Δy, ωx, ωy negated, and one policy
trained from both rolls is pulled towards opposite actions. Mirroring the axes of one roll makes the
two read alike.

Why the part frame: a policy that reads its motion in the part's axes, mirrored for the hinge side, sees
a left- and a right-hinged door as one task; in the hand's or the base's axes they are two (the shipped
door skill, trained on right hinges, opens 0 of 20 left ones), and training over both sides learned
them more slowly (docs/learning.md, "The part frame").

Why deltas from the *measured* TCP pose (robosuite's convention, which the paper's reference code
uses): with a zero action the arm holds still in free space and yields to contact instead of winding
up an ever-growing error against a door that does not move. Stiffness is an acceleration gain
(1/s²): the OSC multiplies it by Λ, so one ``k_max`` fits position and rotation alike.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from cip_tamp.action_config import ACTION_DIM, GRIPPER, WORLD_READING, ActionConfig
from cip_tamp.errors import CipTampError


class ActionError(CipTampError):
    """An action of the wrong shape or with non-finite values."""


class OSCTarget(NamedTuple):
    """What the OSC holds between policy steps: a TCP pose, diagonal gains, a gripper command."""

    X_WD: pin.SE3  # desired TCP pose in the world
    stiffness: np.ndarray  # (6,) diagonal [position; rotation] stiffness, 1/s²
    gripper: float  # in [-1, 1]; > 0 closes
    axes: np.ndarray | None = None  # (3, 3) columns: the stiffness diagonal's axes in the world; None: world axes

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


# Half a turn about the approach axis (TCP z) negates the hand's x and y: Δx, Δy, ωx, ωy change sign,
# the diagonal stiffnesses do not.
_MIRROR = np.array([-1.0, -1.0, 1.0, -1.0, -1.0, 1.0] + [1.0] * (ACTION_DIM - 6))


def grip_mirrored(R_WT: np.ndarray, R_WH: np.ndarray) -> bool:
    """Whether the grip frame mirrors the hand at this grasp: its x axis points down the handle's bar
    (the handle frame's z, :mod:`cip_tamp.scene.handles`), as the grasps with wrist roll π have it."""
    return float(np.dot(R_WT[:, 0], R_WH[:, 2])) < 0.0


def _in_hand_axes(a: np.ndarray, config: ActionConfig, mirrored: bool) -> np.ndarray:
    """An action in the grip frame as the same action in the hand's own axes (an involution)."""
    return a * _MIRROR if config.frame == "grip" and mirrored else a


def _part_axes(part_axes: np.ndarray | None) -> np.ndarray:
    if part_axes is None:
        raise ActionError("an action in the part frame needs the part's axes (PartFrame.axes)")
    return part_axes


def decode_action(action: np.ndarray, X_WT: pin.SE3, config: ActionConfig = WORLD_READING,
                  mirrored: bool = False, part_axes: np.ndarray | None = None) -> OSCTarget:
    """Map an action (clipped to [−1, 1]) at measured TCP pose ``X_WT`` to the target the OSC holds;
    ``mirrored`` (see :func:`grip_mirrored`) only matters in the grip frame, ``part_axes``
    (:attr:`~cip_tamp.scene.part_frame.PartFrame.axes`) only in the part frame."""
    a = _in_hand_axes(_checked(action), config, mirrored)
    dp, dr = config.max_translation * a[0:3], config.max_rotation * a[3:6]
    lo = config.min_stiffness
    stiffness = lo + 0.5 * (a[6:12] + 1.0) * (config.max_stiffness - lo)
    if config.frame == "part":  # world-axis increments, like "world", from the part's (mirrored) axes
        A = _part_axes(part_axes)
        dr_w = np.linalg.det(A) * np.dot(A, dr)
        return OSCTarget(pin.SE3(np.dot(pin.exp3(dr_w), X_WT.rotation), X_WT.translation + np.dot(A, dp)),
                         stiffness, float(a[GRIPPER]), np.array(A))
    if config.frame != "world":
        R = X_WT.rotation
        return OSCTarget(pin.SE3(np.dot(R, pin.exp3(dr)), X_WT.translation + np.dot(R, dp)), stiffness,
                         float(a[GRIPPER]), R.copy())
    return OSCTarget(pin.SE3(np.dot(pin.exp3(dr), X_WT.rotation), X_WT.translation + dp), stiffness, float(a[GRIPPER]))


def encode_action(
    X_WT: pin.SE3,
    X_WD: pin.SE3,
    kp: np.ndarray,
    kr: np.ndarray,
    gripper: float,
    config: ActionConfig = WORLD_READING,
    mirrored: bool = False,
    part_axes: np.ndarray | None = None,
) -> np.ndarray:
    """The inverse of :func:`decode_action` (for scripted experts); ``kp`` and ``kr`` are diagonal
    stiffnesses along the config's frame's axes (an isotropic one is the same in both), clipped to
    its range.

    A step beyond the scales is shortened along its own direction (not clipped per axis, which
    would bend it), so the arm still heads straight at ``X_WD``.
    """
    dp_w, dr_w = X_WD.translation - X_WT.translation, pin.log3(X_WD.rotation @ X_WT.rotation.T)
    if config.frame == "part":  # ω_W = det(A) A ω_P, so ω_P = det(A) Aᵀ ω_W; Δp_P = Aᵀ Δp_W
        A = _part_axes(part_axes)
        dp_w, dr_w = A.T @ dp_w, np.linalg.det(A) * (A.T @ dr_w)
    elif config.frame != "world":  # R_d = R exp(ω_T) = exp(R ω_T) R, so ω_T = Rᵀ ω_W; Δp likewise
        dp_w, dr_w = X_WT.rotation.T @ dp_w, X_WT.rotation.T @ dr_w
    dp = _shorten(dp_w / config.max_translation)
    dr = _shorten(dr_w / config.max_rotation)
    lo = config.min_stiffness
    k = 2.0 * (np.concatenate([kp, kr]) - lo) / (config.max_stiffness - lo) - 1.0
    return _in_hand_axes(np.clip(np.concatenate([dp, dr, k, [gripper]]), -1.0, 1.0), config, mirrored)


def _shorten(v: np.ndarray) -> np.ndarray:
    largest = float(np.max(np.abs(v)))
    return v / largest if largest > 1.0 else v
