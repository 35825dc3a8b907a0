"""The arm's model quantities at one state, from a single pinocchio pass on a fingers-locked model.

Why locked fingers: in the simulator the fingers are held by position motors, so the arm moves
them rigidly; its inertia is the arm block of M and M⁻¹ is that block's inverse, not the arm
block of the full M⁻¹ (which treats the fingers as free and was 3 % off). Why one pass: the
controllers run at the physics rate, and the OSC, the null-space projector and σ all need the
same M, M⁻¹, J, bias torques and TCP pose; ``computeAllTerms`` gives them together in ~5 µs.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dposv, dpotrf, dpotrs

from cip_tamp.errors import CipTampError
from cip_tamp.robot import RobotModel


class ArmDynamics(NamedTuple):
    """Arm-joint quantities in ``spec.arm_joints`` order."""

    q: np.ndarray
    dq: np.ndarray
    X_WT: pin.SE3  # TCP pose
    J: np.ndarray  # 6×dof [linear; angular], LOCAL_WORLD_ALIGNED at the TCP
    M: np.ndarray
    Minv: np.ndarray
    bias: np.ndarray  # Coriolis, centrifugal and gravity torques
    twist: np.ndarray  # (6,) TCP [v; ω] in world axes


class ArmDynamicsModel:
    """The arm with its fingers locked at ``model.finger_position``; one ``data``, not thread-safe."""

    def __init__(self, model: RobotModel) -> None:
        locked = [model.model.getJointId(n) for n in model.spec.finger_joints]
        self.model = pin.buildReducedModel(model.model, locked, model.full_q(np.array(model.spec.home)))
        self.data = self.model.createData()
        order = [self.model.joints[self.model.getJointId(n)].idx_v for n in model.spec.arm_joints]
        if self.model.nv != model.spec.dof or order != list(range(model.spec.dof)):
            raise CipTampError(
                f"robot '{model.spec.name}': the arm joints must be the model's only other joints, in "
                f"kinematic order, for the controllers (got dof order {order} of {self.model.nv})"
            )
        self.tcp_frame_id = self.model.getFrameId(model.spec.tcp_frame)

    def at(self, q: np.ndarray, dq: np.ndarray) -> ArmDynamics:
        """Everything the controllers need at ``(q, dq)``."""
        m, d, fid = self.model, self.data, self.tcp_frame_id
        q = np.asarray(q, dtype=float)
        dq = np.asarray(dq, dtype=float)
        pin.computeAllTerms(m, d, q, dq)
        X_WT = pin.updateFramePlacement(m, d, fid)  # the TCP only, returned as a copy
        J = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
        Minv = pin.computeMinverse(m, d, q)
        return ArmDynamics(q, dq, X_WT, J, d.M.copy(), Minv, d.nle.copy(), np.dot(J, dq))


class ControlTorque(NamedTuple):
    """A controller's output, split so σ can treat the task apart from compensation.

    ``J`` is the task's Jacobian; :meth:`nullspace_acceleration` gives the joint acceleration
    nearest a wished one that the task does not see. A joint-space task has J = I: no null space.
    """

    task: np.ndarray  # what the controller adds to reach its goal
    bias: np.ndarray  # gravity/Coriolis compensation
    J: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.task + self.bias

    def nullspace_acceleration(self, acc: np.ndarray) -> np.ndarray:
        """(I − J⁺J)·acc: J·result = 0, so the torque M·result adds no task-space acceleration.

        Why this and not the dynamically consistent Nᵀ on a torque: Nᵀ's M-weighted projection can
        reverse a single joint's component (it moved a joint *towards* its limit); the Euclidean
        projection never does (accᵀ(I − J⁺J)acc ≥ 0).
        """
        return acc - self.J.T @ spd_solve(self.J @ self.J.T, self.J @ acc)


def spd_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with A x = b for a symmetric positive-definite A, by Cholesky (LAPACK dposv)."""
    _, x, info = dposv(A, b)
    if info != 0:
        raise CipTampError(f"matrix not positive definite (LAPACK dposv info {info}); is the arm singular?")
    return x


class NullSpace:
    """(I − J⁺J)·acc for one J, with J Jᵀ factored once: σ asks for several projections per physics
    step, and the factorisation is most of each one. Same LAPACK calls as :func:`spd_solve` (dposv is
    dpotrf then dpotrs), so the result is :meth:`ControlTorque.nullspace_acceleration`'s, bit for bit.
    """

    def __init__(self, J: np.ndarray) -> None:
        self.J, self.JT = J, J.T
        self._factor, info = dpotrf(np.dot(J, J.T))
        if info != 0:
            raise CipTampError(f"matrix not positive definite (LAPACK dpotrf info {info}); is the arm singular?")

    def project(self, acc: np.ndarray) -> np.ndarray:
        x, _ = dpotrs(self._factor, np.dot(self.J, acc))
        return acc - np.dot(self.JT, x)
