"""RobotModel: the arm's kinematics and dynamics on pinocchio, in the RobotSpec's joint order.

Why its own model: planning, IK and control never ask the simulator, so the same code can drive a
real robot. Every public function takes ``q`` as the arm's joint vector (length ``spec.dof``, order
``spec.arm_joints``); finger joints, if any, sit at ``finger_position`` (they barely change the arm's
dynamics, but they are part of the mass matrix the simulator uses).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cip_tamp.errors import ConfigError, UnknownNameError
from cip_tamp.robot.spec import RobotSpec

ArrayF = np.ndarray


class RobotModel:
    """Pinocchio model of one robot; cheap to query (µs per call), not thread-safe (one ``data``)."""

    def __init__(self, spec: RobotSpec, finger_position: float | None = None) -> None:
        self.spec = spec
        self.model = pin.buildModelFromUrdf(str(spec.urdf_path))
        self.data = self.model.createData()
        self.arm_q_index = self._q_indices(spec.arm_joints)
        self.arm_v_index = self._v_indices(spec.arm_joints)
        self.finger_q_index = self._q_indices(spec.finger_joints)
        names = [f.name for f in self.model.frames]
        if not self.model.existFrame(spec.tcp_frame):
            raise UnknownNameError(f"frame of robot '{spec.name}' (tcp_frame)", spec.tcp_frame, names)
        self.tcp_frame_id = self.model.getFrameId(spec.tcp_frame)
        self.lower = np.array(spec.limits.lower)
        self.upper = np.array(spec.limits.upper)
        self._check_limits_inside_urdf()
        width = spec.gripper.max_width if spec.gripper else 0.0
        self.finger_position = width / 2 if finger_position is None else finger_position
        self._q_full = pin.neutral(self.model)
        self._q_full[self.finger_q_index] = self.finger_position

    # -- joint ordering --------------------------------------------------------------------------
    def _joint_id(self, name: str) -> int:
        if not self.model.existJointName(name):
            known = [n for n in self.model.names if n != "universe"]
            raise UnknownNameError(f"joint of robot '{self.spec.name}'", name, known)
        return self.model.getJointId(name)

    def _q_indices(self, names: tuple[str, ...]) -> np.ndarray:
        return np.array([self.model.joints[self._joint_id(n)].idx_q for n in names], dtype=int)

    def _v_indices(self, names: tuple[str, ...]) -> np.ndarray:
        return np.array([self.model.joints[self._joint_id(n)].idx_v for n in names], dtype=int)

    def _check_limits_inside_urdf(self) -> None:
        lo = self.model.lowerPositionLimit[self.arm_q_index]
        hi = self.model.upperPositionLimit[self.arm_q_index]
        for i in range(self.spec.dof):
            if self.lower[i] < lo[i] - 1e-9 or self.upper[i] > hi[i] + 1e-9:
                raise ConfigError(
                    self.spec.source or self.spec.name,
                    f"limits[{i}]",
                    f"[{self.lower[i]}, {self.upper[i]}] exceeds the URDF's range [{lo[i]:.4f}, {hi[i]:.4f}]",
                )

    def full_q(self, q: ArrayF) -> ArrayF:
        """Arm joint vector → pinocchio configuration (fingers at ``finger_position``)."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.spec.dof,):
            raise ValueError(f"expected {self.spec.dof} arm joint values, got shape {q.shape}")
        full = self._q_full.copy()
        full[self.arm_q_index] = q
        return full

    def frame_id(self, frame: str | None) -> int:
        if frame is None:
            return self.tcp_frame_id
        if not self.model.existFrame(frame):
            raise UnknownNameError(f"frame of robot '{self.spec.name}'", frame, [f.name for f in self.model.frames])
        return self.model.getFrameId(frame)

    # -- kinematics ------------------------------------------------------------------------------
    def forward_kinematics(self, q: ArrayF, frame: str | None = None) -> pin.SE3:
        """X_WF: pose of ``frame`` (default the TCP) in the robot base frame."""
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, self.full_q(q))
        return pin.SE3(self.data.oMf[fid])

    def jacobian(self, q: ArrayF, frame: str | None = None) -> ArrayF:
        """6×dof Jacobian [linear; angular] at the frame origin, axes aligned with the world."""
        fid = self.frame_id(frame)
        J = pin.computeFrameJacobian(self.model, self.data, self.full_q(q), fid, pin.LOCAL_WORLD_ALIGNED)
        return J[:, self.arm_v_index]

    def mass_matrix(self, q: ArrayF) -> ArrayF:
        M = pin.crba(self.model, self.data, self.full_q(q))
        return M[np.ix_(self.arm_v_index, self.arm_v_index)]

    def gravity(self, q: ArrayF) -> ArrayF:
        return pin.computeGeneralizedGravity(self.model, self.data, self.full_q(q))[self.arm_v_index]

    def nonlinear_effects(self, q: ArrayF, dq: ArrayF) -> ArrayF:
        """Coriolis, centrifugal and gravity torques (fingers at rest)."""
        v = np.zeros(self.model.nv)
        v[self.arm_v_index] = dq
        return pin.nonLinearEffects(self.model, self.data, self.full_q(q), v)[self.arm_v_index]

    def task_inertia(self, q: ArrayF, frame: str | None = None, jacobian: ArrayF | None = None) -> ArrayF:
        """Operational-space inertia Λ = (J M⁻¹ Jᵀ)⁻¹ (6×6), pseudo-inverted near singularities."""
        J = self.jacobian(q, frame) if jacobian is None else jacobian
        inv = J @ np.linalg.solve(self.mass_matrix(q), J.T)
        return np.linalg.pinv(inv, rcond=1e-6)

    def manipulability(self, q: ArrayF, frame: str | None = None) -> float:
        """Yoshikawa's measure √det(J Jᵀ): zero at a singularity, larger is more dexterous."""
        J = self.jacobian(q, frame)
        return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))

    def joint_limit_penalty(self, q: ArrayF, k: float = 100.0) -> float:
        """p = 1 − exp(−k ∏ᵢ (qᵢ−lᵢ)(uᵢ−qᵢ)/(uᵢ−lᵢ)²): ≈1 mid-range, → 0 at any limit."""
        q = np.asarray(q, dtype=float)
        span = self.upper - self.lower
        prod = float(np.prod((q - self.lower) * (self.upper - q) / span**2))
        return float(1.0 - np.exp(-k * max(prod, 0.0)))

    def within_limits(self, q: ArrayF, tol: float = 1e-9) -> bool:
        q = np.asarray(q)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def random_configuration(self, rng: np.random.Generator, margin: float = 0.0) -> ArrayF:
        return rng.uniform(self.lower + margin, self.upper - margin)
