"""Grasps in the object's frame, and the features the initiation classifier sees.

Why the object frame: the frame O of a grasp is the part's handle link, so a grasp found on one
scene follows the handle when the cabinet is placed elsewhere or the door is already ajar
(``X_WG = X_WO · X_OG``). Features are in O too, so outcomes from one placement inform another.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from cip_tamp.perception import GraspCandidate

FEATURES = ("x", "y", "z", "approach_x", "approach_y", "approach_z", "closing_x", "closing_y", "closing_z", "width")


@dataclass(frozen=True, eq=False)
class ObjectGrasp:
    """A grasp pose ``X_OG`` in the part's handle-link frame and the width the cloud showed between the pads."""

    X_OG: pin.SE3
    width: float

    def features(self) -> np.ndarray:
        """Position, approach axis (+z), closing axis (y; sign fixed so its largest entry is positive), width."""
        R = self.X_OG.rotation
        closing = R[:, 1] * (1.0 if R[np.argmax(np.abs(R[:, 1])), 1] >= 0 else -1.0)
        return np.concatenate([self.X_OG.translation, R[:, 2], closing, [self.width]])

    def in_world(self, X_WO: pin.SE3) -> pin.SE3:
        return X_WO * self.X_OG

    def to_dict(self) -> dict[str, Any]:
        return {"position": self.X_OG.translation.tolist(), "rotation": self.X_OG.rotation.tolist(),
                "width": self.width}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ObjectGrasp:
        R = np.asarray(data["rotation"], dtype=float)
        if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-6):
            raise ValueError("rotation is not a 3x3 rotation matrix")
        return cls(pin.SE3(R, np.asarray(data["position"], dtype=float).reshape(3)), float(data["width"]))


def to_object_frame(candidates: Sequence[GraspCandidate], X_WO: pin.SE3) -> list[ObjectGrasp]:
    """Perceived world-frame candidates as grasps in the object frame O."""
    X_OW = X_WO.inverse()
    return [ObjectGrasp(X_OW * c.X_WG, c.width) for c in candidates]


def feature_matrix(grasps: Sequence[ObjectGrasp]) -> np.ndarray:
    return np.array([g.features() for g in grasps]).reshape(len(grasps), len(FEATURES))
