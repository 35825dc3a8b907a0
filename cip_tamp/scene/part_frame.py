"""A part's own frame and handedness: where an object-centric policy reads its observations and actions.

Why: a policy whose observation and action are in the robot base's axes learns one cabinet placement
and one hinge side; in the part's frame every placement looks alike, and mirrored for a left-hinged door
(handedness −1) a left door looks like a right one, so one policy can serve both.

The frame P is fixed (it does not swing with the door): its origin is the handle's centre with the part
closed, x the handle's outward normal there (out of the face, towards a robot in front of it), z the
object's up axis made orthogonal to x, y = z × x. Handedness is −1 when the part turns about P's z the
other way than a right-hinged door (a left-hinged door), else +1 (drawers, slides, a lever's horizontal
hinge). The mirror is the reflection M = diag(1, −1, 1) across P's x–z plane: points and displacements
map as p ↦ M p, axial vectors (angular velocities, axis-angles) as ω ↦ det(M) M ω = −M ω, rotations as
R ↦ M R M; each map is its own inverse.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from cip_tamp.scene.articulation import Part

if TYPE_CHECKING:
    from cip_tamp.scene.domain import SceneObject

MIRROR = np.diag([1.0, -1.0, 1.0])
_VERTICAL = 0.5  # |hinge axis · z| above this: the part turns about a vertical axis, a hinge side exists


def mirror_point(p: np.ndarray) -> np.ndarray:
    """A point or displacement (…, 3) reflected across the x–z plane."""
    return np.asarray(p, dtype=float) * np.diag(MIRROR)


def mirror_axial(w: np.ndarray) -> np.ndarray:
    """An axial vector (…, 3): a reflection flips its sense, ω ↦ −M ω."""
    return -mirror_point(w)


def mirror_rotation(R: np.ndarray) -> np.ndarray:
    """A rotation (3, 3) seen in the mirror, M R M (a proper rotation again)."""
    return MIRROR @ np.asarray(R, dtype=float) @ MIRROR


@dataclass(frozen=True)
class PartFrame:
    """``X_WP`` of one part and its handedness (+1 or −1)."""

    X_WP: pin.SE3
    handedness: int

    @property
    def axes(self) -> np.ndarray:
        """A = R_WP M^h (det = handedness): world = A · (mirrored part-frame vector) for points and
        displacements; axial vectors take an extra factor det A."""
        R = self.X_WP.rotation
        return R @ MIRROR if self.handedness < 0 else R.copy()

    def point(self, p_W: np.ndarray) -> np.ndarray:
        """A world point in the (mirrored) part frame."""
        return self.axes.T @ (np.asarray(p_W, dtype=float) - self.X_WP.translation)

    def vector(self, v_W: np.ndarray) -> np.ndarray:
        """A world displacement in the (mirrored) part frame."""
        return self.axes.T @ np.asarray(v_W, dtype=float)

    def rotation(self, R_W: np.ndarray) -> np.ndarray:
        """A world orientation in the (mirrored) part frame: Aᵀ R A (a rotation for either handedness)."""
        A = self.axes
        return A.T @ np.asarray(R_W, dtype=float) @ A


def part_frame(obj: SceneObject, part: Part) -> PartFrame:
    """The frame of ``part`` of ``obj``, from the object's link poses with the part closed."""
    poses = obj.link_poses({part.joint: part.closed})
    X_WH = poses[part.handle_link]
    x = -X_WH.rotation[:, 0]  # the handle's x points into its mounting face (cip_tamp.scene.handles)
    up = obj.X_WO.rotation[:, 2]
    z = up - np.dot(up, x) * x
    if np.linalg.norm(z) < 1e-6:  # a handle facing up: take the grip axis for z
        z = X_WH.rotation[:, 2]
    z /= np.linalg.norm(z)
    R = np.column_stack([x, np.cross(z, x), z])
    joint = obj.articulation.joint(part.joint)
    handedness = 1
    if joint.type == "revolute":
        axis_W = (poses[joint.parent] * joint.X_PJ).rotation @ np.asarray(joint.axis, dtype=float)
        turn = float(np.dot(axis_W, z)) * np.sign(part.open - part.closed)
        handedness = -1 if turn < -_VERTICAL else 1
    return PartFrame(pin.SE3(R, X_WH.translation.copy()), handedness)
