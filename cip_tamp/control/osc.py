"""Variable-impedance operational-space control (OSC) of the TCP.

τ = Jₚᵀ Λₚ [Kₚ(p_d − p) − Dₚ v] + J_Rᵀ Λ_R [K_R log(R_d Rᵀ) − D_R ω] + Nᵀ M(−d_n q̇) + bias,
with D = 2ζ√K (ζ = 1: critical damping; K diagonal in world axes, or in the hand's for a TCP-frame
action: A diag(k) Aᵀ), Λₚ = (Jₚ M⁻¹ Jₚᵀ)⁻¹ and Λ_R likewise (decoupled, as in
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
from scipy.linalg.lapack import dposv

from cip_tamp.control.action import OSCTarget
from cip_tamp.control.dynamics import ArmDynamics, ControlTorque
from cip_tamp.errors import CipTampError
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
    return OSCLaw(config, target)(dyn)


class OSCLaw:
    """:func:`osc_torque` with one target held: what depends only on the target and the config (its
    pose as arrays, √K damping) is computed once per policy step, not at every physics step.

    Why a class: the controller runs 12 times per policy step, and at 6×6/7×7 every numpy call's
    overhead (~1 µs) is what costs, not the arithmetic. The expressions are :func:`osc_torque`'s,
    in the same order, so the torques are the same to the last bit.
    """

    def __init__(self, config: OSCConfig = OSCConfig(), target: OSCTarget | None = None) -> None:
        self.config = config
        self._regularisation = config.regularisation * np.eye(6)
        if target is not None:
            self.hold(target)

    def hold(self, target: OSCTarget) -> None:
        k = target.stiffness
        self.target = target
        self._p_d, self._R_d = target.X_WD.translation, target.X_WD.rotation
        self._k, self._kd = k, (2.0 * self.config.damping_ratio) * np.sqrt(k)
        self._axes = target.axes

    def __call__(self, dyn: ArmDynamics) -> ControlTorque:
        # np.dot, not @: the same BLAS calls (bit-identical results) with a third less overhead
        dot, d_n = np.dot, self.config.nullspace_damping
        J, JT = dyn.J, dyn.J.T
        lam_inv = dot(dot(J, dyn.Minv), JT)
        lam_inv += self._regularisation  # + 0.0 off the diagonal: exact
        X = dyn.X_WT
        error = np.concatenate((self._p_d - X.translation, pin.log3(dot(self._R_d, X.rotation.T))))
        if self._axes is None:
            acc = self._k * error - self._kd * dyn.twist
        else:  # K = A diag(k) Aᵀ per 3-block: the gains act along the target's axes (a TCP-frame action).
            # K and D as 6×6 matrices precomputed in hold() took 15 µs per call against 21-27 µs for this
            # form (`cip-tamp bench control`), but they round differently and every TCP-frame result in
            # docs/ was measured with this form: runs would no longer repeat them to the last digit
            A, twist = self._axes, dyn.twist
            local = (self._k * np.concatenate((dot(error[:3], A), dot(error[3:], A)))
                     - self._kd * np.concatenate((dot(twist[:3], A), dot(twist[3:], A))))
            acc = np.concatenate((dot(A, local[:3]), dot(A, local[3:])))
        # Λ⁻¹ with its off-diagonal blocks zeroed is blockdiag(Λₚ⁻¹, Λ_R⁻¹); Cholesky solves (LAPACK
        # directly: numpy's inv costs 4× as much per call at this size, which is all that matters here).
        _, wrench, info = dposv(lam_inv * _DIAGONAL_BLOCKS, acc)
        # null-space damping −d_n Nᵀ M q̇ = −d_n (M q̇ − Jᵀ Λ J q̇)
        _, damp, info2 = dposv(lam_inv, dyn.twist)
        if info or info2:
            raise CipTampError(f"Λ⁻¹ not positive definite (LAPACK dposv info {info or info2}); is the arm singular?")
        wrench += d_n * damp
        return ControlTorque(dot(JT, wrench) - d_n * dot(dyn.M, dyn.dq), dyn.bias, J)
