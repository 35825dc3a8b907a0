"""Joint-space impedance tracking of a timed joint trajectory (what the motion layer's plans run on).

τ = M [K(q_d − q) + D(q̇_d − q̇)] + bias with D = 2ζ√K: an acceleration-level gain, so one K suits the
heavy shoulder and the light wrist alike. Its output has an empty null space (J = I), so σ's
null-space term does nothing here and only its blocking, restoring and torque limits act.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cip_tamp.control.dynamics import ArmDynamics, ControlTorque
from cip_tamp.errors import CipTampError
from cip_tamp.schema import require


@dataclass(frozen=True)
class JointImpedanceConfig:
    stiffness: float = 400.0  # 1/s²
    damping_ratio: float = 1.0

    def __post_init__(self) -> None:
        require(self.stiffness > 0, "stiffness", "expected a positive number")
        require(self.damping_ratio > 0, "damping_ratio", "expected a positive number")


class JointTrajectory:
    """Waypoints ``positions`` (N×dof) at increasing ``times`` (s); linear in between, held after the end."""

    def __init__(self, times: np.ndarray, positions: np.ndarray) -> None:
        self.times = np.asarray(times, dtype=float)
        self.positions = np.asarray(positions, dtype=float)
        if self.positions.ndim != 2 or len(self.times) != len(self.positions) or len(self.times) < 2:
            raise CipTampError(
                f"a joint trajectory needs N >= 2 times and N×dof positions, got {self.times.shape} "
                f"and {self.positions.shape}"
            )
        if np.any(np.diff(self.times) <= 0):
            raise CipTampError("joint trajectory times must be strictly increasing")
        self.velocities = np.diff(self.positions, axis=0) / np.diff(self.times)[:, None]

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0])

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Desired (q, q̇) at time ``t``."""
        if t >= self.times[-1]:
            return self.positions[-1], np.zeros(self.positions.shape[1])
        i = max(int(np.searchsorted(self.times, t, side="right")) - 1, 0)
        s = (max(t, self.times[0]) - self.times[i]) / (self.times[i + 1] - self.times[i])
        return self.positions[i] + s * (self.positions[i + 1] - self.positions[i]), self.velocities[i]


def joint_impedance_torque(
    dyn: ArmDynamics, q_d: np.ndarray, dq_d: np.ndarray, config: JointImpedanceConfig = JointImpedanceConfig()
) -> ControlTorque:
    """Torque that pulls the arm onto ``(q_d, q̇_d)``."""
    k = config.stiffness
    acc = k * (q_d - dyn.q) + 2.0 * config.damping_ratio * np.sqrt(k) * (dq_d - dyn.dq)
    return ControlTorque(dyn.M @ acc, dyn.bias, np.eye(len(dyn.q)))
