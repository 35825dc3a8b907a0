"""Pose conversions between ``pinocchio.SE3`` (the project's convention) and PyBullet (pos, quat xyzw)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin


def se3_to_pb(X: pin.SE3) -> tuple[list[float], list[float]]:
    q = pin.Quaternion(X.rotation)
    return X.translation.tolist(), [q.x, q.y, q.z, q.w]


def pb_to_se3(position: Sequence[float], quat_xyzw: Sequence[float]) -> pin.SE3:
    x, y, z, w = quat_xyzw
    q = pin.Quaternion(w, x, y, z)
    q.normalize()
    return pin.SE3(q.matrix(), np.asarray(position, dtype=float))
