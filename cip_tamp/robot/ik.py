"""Inverse kinematics: damped least squares with random restarts, ranked by manipulability.

Why several solutions: a grasp reached with the arm folded against a joint limit is a grasp the
contact policy cannot use. :func:`solve_ik` returns distinct in-limit solutions, best first by
manipulability × joint-limit penalty (the paper's "MV" ranking); ``rank=False`` keeps the order
found (the naive-IK ablation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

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
    """One damped-least-squares descent from ``q``, clipped to the limits each step."""
    m, d = model.model, model.data
    err = np.full(6, np.inf)
    for it in range(cfg.max_iterations):
        qf = model.full_q(q)
        pin.framesForwardKinematics(m, d, qf)
        X_FT = d.oMf[fid].actInv(X_WT)
        err = pin.log6(X_FT).vector
        if np.linalg.norm(err[:3]) < cfg.position_tolerance and np.linalg.norm(err[3:]) < cfg.rotation_tolerance:
            return q, err, it
        J = pin.computeFrameJacobian(m, d, qf, fid, pin.LOCAL)[:, model.arm_v_index]
        Jl = pin.Jlog6(X_FT.inverse()) @ J
        dq = Jl.T @ np.linalg.solve(Jl @ Jl.T + cfg.damping * np.eye(6), err)
        norm = np.linalg.norm(dq)
        if norm > cfg.max_step:
            dq *= cfg.max_step / norm
        q = np.clip(q + dq, model.lower, model.upper)
    return q, err, cfg.max_iterations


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
    rng = np.random.default_rng(config.seed)
    start = np.asarray(model.spec.home if q_start is None else q_start, dtype=float)
    found: list[IKSolution] = []
    best = (np.inf, np.inf)
    for attempt in range(config.restarts):
        q0 = np.clip(start, model.lower, model.upper) if attempt == 0 else model.random_configuration(rng)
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
