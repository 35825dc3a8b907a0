"""Inverse kinematics: damped least squares with random restarts, ranked by manipulability.

Why several solutions: a grasp reached with the arm folded against a joint limit is a grasp the
contact policy cannot use. :func:`solve_ik` returns distinct in-limit solutions, best first by
manipulability × joint-limit penalty (the paper's "MV" ranking); ``rank=False`` keeps the order
found (the naive-IK ablation).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import sqrt
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dgesv as _dgesv

from cip_tamp.errors import CipTampError
from cip_tamp.robot.model import RobotModel
from cip_tamp.schema import require


@dataclass(frozen=True)
class IKConfig:
    """Solver settings: tolerances of 1e-5 m / 1e-4 rad; targets near the wrist limits can need
    hundreds of iterations, so the cap is generous (a converging descent stops early)."""

    max_iterations: int = 500
    restarts: int = 20
    solutions: int = 4
    position_tolerance: float = 1e-5
    rotation_tolerance: float = 1e-4
    damping: float = 1e-6
    max_step: float = 0.5
    distinct_distance: float = 0.2
    penalty_gain: float = 100.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("max_iterations", "restarts", "solutions"):
            require(getattr(self, name) >= 1, name, "expected at least 1")
        for name in ("position_tolerance", "rotation_tolerance", "damping", "max_step"):
            require(getattr(self, name) > 0, name, "expected a positive number")


class IKSolution(NamedTuple):
    q: np.ndarray
    position_error: float
    rotation_error: float
    manipulability: float
    limit_penalty: float
    iterations: int

    @property
    def score(self) -> float:
        return self.manipulability * self.limit_penalty


class NoIKSolution(CipTampError):
    """No restart converged; carries the target and the closest attempt."""

    def __init__(self, target: pin.SE3, best_position_error: float, best_rotation_error: float, attempts: int):
        self.target = target
        self.best_position_error, self.best_rotation_error = best_position_error, best_rotation_error
        self.attempts = attempts
        p = np.round(target.translation, 3).tolist()
        super().__init__(
            f"no IK solution for target at {p} after {attempts} attempts (closest: "
            f"{best_position_error * 1000:.1f} mm, {best_rotation_error:.3f} rad); the pose may be out of reach"
        )


def _descend(model: RobotModel, fid: int, X_WT: pin.SE3, q: np.ndarray, cfg: IKConfig) -> tuple[np.ndarray, np.ndarray, int]:
    """One damped-least-squares descent from ``q``, clipped to the limits each step.

    The loop is the hot path of every head and tail (a failing seed burns its whole budget), so its
    Python overhead is cut to the bone while the arithmetic stays bit for bit that of the textbook
    form (``framesForwardKinematics``, ``np.linalg.solve``, ``np.linalg.norm``, ``np.clip``): the
    configuration buffer is reused, only the TCP frame is placed, the 6×6 system goes straight to
    LAPACK's ``dgesv`` (the LU ``np.linalg.solve`` calls, without its Python-side checks; ~5 µs
    instead of ~25), norms are ``sqrt(x·x)`` as in ``np.linalg.norm``.
    """
    m, d = model.model, model.data
    qf = model.full_q(q)
    arm_q, arm_v = _index(model.arm_q_index), _index(model.arm_v_index)
    lower, upper = model.lower, model.upper
    damping = cfg.damping * np.eye(6)
    pos_tol, rot_tol, max_step = cfg.position_tolerance, cfg.rotation_tolerance, cfg.max_step
    err = np.full(6, np.inf)
    for it in range(cfg.max_iterations):
        qf[arm_q] = q
        pin.forwardKinematics(m, d, qf)
        X_FT = pin.updateFramePlacement(m, d, fid).actInv(X_WT)
        err = pin.log6(X_FT).vector
        p, r = err[:3], err[3:]
        if sqrt(p @ p) < pos_tol and sqrt(r @ r) < rot_tol:
            return q, err, it
        J = pin.computeFrameJacobian(m, d, qf, fid, _LOCAL)[:, arm_v]
        Jl = pin.Jlog6(X_FT.inverse()) @ J
        dq = Jl.T @ _solve(Jl @ Jl.T + damping, err)
        norm = sqrt(dq @ dq)
        if norm > max_step:
            dq *= max_step / norm
        q = np.minimum(np.maximum(q + dq, lower), upper)
    return q, err, cfg.max_iterations


_LOCAL = pin.ReferenceFrame.LOCAL


def _index(index: np.ndarray) -> slice | np.ndarray:
    """A contiguous index array as a slice (a view, no copy), else the array."""
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(A, b)`` for one small system, through LAPACK's ``dgesv`` directly (the same
    LU with partial pivoting); a singular ``A`` falls back to numpy, which raises as before."""
    _, _, x, info = _dgesv(A, b)
    return x if info == 0 else np.linalg.solve(A, b)


def solve_ik(
    model: RobotModel,
    X_WT: pin.SE3,
    q_start: np.ndarray | None = None,
    frame: str | None = None,
    config: IKConfig = IKConfig(),
    rank: bool = True,
) -> list[IKSolution]:
    """Distinct in-limit joint vectors putting ``frame`` (default TCP) at ``X_WT``, best first.

    The first descent starts from ``q_start`` (default: home), the rest from uniform random
    configurations drawn from ``config.seed``. Raises :class:`NoIKSolution` when none converges.
    """
    fid = model.frame_id(frame)
    rng = None  # made at the first restart: a descent that converges from q_start needs none
    start = np.asarray(model.spec.home if q_start is None else q_start, dtype=float)
    found: list[IKSolution] = []
    best = (np.inf, np.inf)
    for attempt in range(config.restarts):
        if attempt == 0:
            q0 = np.clip(start, model.lower, model.upper)
        else:
            rng = np.random.default_rng(config.seed) if rng is None else rng
            q0 = model.random_configuration(rng)
        q, err, iters = _descend(model, fid, X_WT, q0, config)
        pe, re = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
        if pe + re < sum(best):
            best = (pe, re)
        if pe >= config.position_tolerance or re >= config.rotation_tolerance:
            continue
        if any(np.max(np.abs(q - s.q)) < config.distinct_distance for s in found):
            continue
        found.append(
            IKSolution(q, pe, re, model.manipulability(q, frame), model.joint_limit_penalty(q, config.penalty_gain), iters)
        )
        if len(found) >= config.solutions:
            break
    if not found:
        raise NoIKSolution(X_WT, best[0], best[1], config.restarts)
    return sorted(found, key=lambda s: -s.score) if rank else found
