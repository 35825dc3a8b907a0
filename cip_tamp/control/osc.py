"""Variable-impedance operational-space control (OSC) of the TCP.

τ = Jₚᵀ Λₚ [Kₚ(p_d − p) − Dₚ v] + J_Rᵀ Λ_R [K_R log(R_d Rᵀ) − D_R ω] + Nᵀ M(−d_n q̇) + bias,
with D = 2ζ√K (ζ = 1: critical damping), Λₚ = (Jₚ M⁻¹ Jₚᵀ)⁻¹ and Λ_R likewise (decoupled, as in
robosuite: translation gains do not leak into rotation through Λ's off-diagonal block), and the
rotation error the SO(3) log in world axes. The null-space term damps the redundant self-motion
of a 7-DoF arm, which the task does not see and which would otherwise drift; it is part of the
controller, not of σ, so it stays when σ is switched off; Nᵀ uses the full Λ, so it does not
accelerate the TCP. Λ is never formed: Cholesky solves with Λ⁻¹ give its products.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cip_tamp.control.action import OSCTarget
from cip_tamp.control.dynamics import ArmDynamics, ControlTorque, spd_solve
from cip_tamp.schema import require

_DIAGONAL_BLOCKS = np.zeros((6, 6))
_DIAGONAL_BLOCKS[:3, :3] = _DIAGONAL_BLOCKS[3:, 3:] = 1.0


@dataclass(frozen=True)
class OSCConfig:
    damping_ratio: float = 1.0
    nullspace_damping: float = 10.0  # 1/s, on joint velocity, inside the task's null space
    regularisation: float = 1e-6  # added to Λ⁻¹ before inverting, so singular poses stay finite

    def __post_init__(self) -> None:
        require(self.damping_ratio > 0, "damping_ratio", "expected a positive number")
        require(self.nullspace_damping >= 0, "nullspace_damping", "expected a non-negative number")
        require(self.regularisation > 0, "regularisation", "expected a positive number")


def pose_error(X_WT: pin.SE3, X_WD: pin.SE3) -> np.ndarray:
    """(6,) [p_d − p; log(R_d Rᵀ)] in world axes."""
    R = X_WT.rotation
    return np.concatenate([X_WD.translation - X_WT.translation, pin.log3(X_WD.rotation @ R.T)])


def osc_torque(dyn: ArmDynamics, target: OSCTarget, config: OSCConfig = OSCConfig()) -> ControlTorque:
    """Joint torques that drive the TCP towards ``target`` with its stiffness."""
    J, JT = dyn.J, dyn.J.T
    lam_inv = J @ dyn.Minv @ JT
    lam_inv.flat[::7] += config.regularisation
    k = target.stiffness
    acc = k * pose_error(dyn.X_WT, target.X_WD) - (2.0 * config.damping_ratio) * np.sqrt(k) * dyn.twist
    # Λ⁻¹ with its off-diagonal blocks zeroed is blockdiag(Λₚ⁻¹, Λ_R⁻¹); Cholesky solves (LAPACK
    # directly: numpy's inv costs 4× as much per call at this size, which is all that matters here).
    wrench = spd_solve(lam_inv * _DIAGONAL_BLOCKS, acc)
    # null-space damping −d_n Nᵀ M q̇ = −d_n (M q̇ − Jᵀ Λ J q̇)
    wrench += config.nullspace_damping * spd_solve(lam_inv, dyn.twist)
    task = JT @ wrench - config.nullspace_damping * (dyn.M @ dyn.dq)
    return ControlTorque(task, dyn.bias, J)
