"""How finely a joint-space motion must be checked so that no point of the robot jumps too far.

Why not OMPL's fixed resolution: a fraction of the space's extent is one number for every joint, yet
a radian at the shoulder sweeps the hand ~1 m while a radian at the wrist sweeps it ~0.1 m. Bounding
the Cartesian displacement of every robot point by Σᵢ |Δqᵢ| rᵢ (rᵢ: the farthest robot point from
joint i, over sampled configurations) gives as many checks as needed, and no more.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
import pinocchio as pin

from cip_tamp.motion.robot_geometry import RobotHull
from cip_tamp.robot import RobotModel


def lever_arms(robot: RobotModel, hulls: Sequence[RobotHull], samples: int = 100, seed: int = 0,
               margin: float = 1.1) -> np.ndarray:
    """rᵢ per arm joint: farthest hull vertex below joint i from its origin (sampled maximum × ``margin``)."""
    model, data = robot.model, robot.model.createData()
    arm_joints = [model.getJointId(n) for n in robot.spec.arm_joints]

    def below(j: int, k: int) -> bool:  # is joint k in the subtree of joint j?
        while k != 0 and k != j:
            k = model.parents[k]
        return k == j

    rng = np.random.default_rng(seed)
    radii = np.zeros(len(arm_joints))
    for _ in range(samples):
        pin.forwardKinematics(model, data, robot.full_q(robot.random_configuration(rng)))
        for i, j in enumerate(arm_joints):
            origin = data.oMi[j].translation
            for h in hulls:
                if below(j, h.joint):
                    X = data.oMi[h.joint] * h.X_JG
                    pts = h.vertices @ X.rotation.T + X.translation
                    radii[i] = max(radii[i], float(np.max(np.linalg.norm(pts - origin, axis=1))))
    return radii * margin


def motion_steps(q1: np.ndarray, q2: np.ndarray, radii: np.ndarray, max_motion: float) -> int:
    """Number of equal sub-steps so that no robot point moves more than ``max_motion`` per step."""
    return max(1, int(np.ceil(float(np.abs(np.asarray(q2) - np.asarray(q1)) @ radii) / max_motion)))


@lru_cache(maxsize=1024)
def bisection_order(n: int) -> np.ndarray:
    """Fractions k/n (k = 1..n): the end first, then midpoints coarse-to-fine (breadth first), so a
    collision anywhere is found early. Cached (edges of similar length recur); read-only.

    Long edges are built one level of the bisection at a time with numpy (breadth-first order is
    the order within a level, children (lo, mid) before (mid, hi)); short ones interval by interval,
    where numpy's per-call cost would dominate. Both give the same array."""
    order = _bisection_levels(n) if n >= 256 else _bisection_queue(n)
    fractions = np.array(order, dtype=float) / n
    fractions.flags.writeable = False
    return fractions


def _bisection_queue(n: int) -> list[int]:
    order, intervals = [n], deque([(0, n)])
    while intervals:
        lo, hi = intervals.popleft()
        if hi - lo < 2:
            continue
        mid = (lo + hi) // 2
        order.append(mid)
        intervals.extend(((lo, mid), (mid, hi)))
    return order


def _bisection_levels(n: int) -> np.ndarray:
    order, lo, hi = [np.array([n])], np.array([0]), np.array([n])
    while len(lo):
        split = hi - lo >= 2
        lo, hi = lo[split], hi[split]
        mid = (lo + hi) // 2
        order.append(mid)
        children_lo, children_hi = np.empty(2 * len(mid), dtype=mid.dtype), np.empty(2 * len(mid), dtype=mid.dtype)
        children_lo[0::2], children_lo[1::2], children_hi[0::2], children_hi[1::2] = lo, mid, mid, hi
        lo, hi = children_lo, children_hi
    return np.concatenate(order)
