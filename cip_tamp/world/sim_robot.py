"""The robot in PyBullet, loaded from a RobotSpec; all indices come from joint and link names."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p

from cip_tamp.robot.spec import RobotSpec
from cip_tamp.world.bodies import BodyIndex
from cip_tamp.world.convert import pb_to_se3, se3_to_pb

_FLAGS = p.URDF_USE_INERTIA_FROM_FILE | p.URDF_USE_SELF_COLLISION


class SimRobot:
    def __init__(self, client: int, spec: RobotSpec) -> None:
        self.client, self.spec = client, spec
        pos, quat = se3_to_pb(pin.SE3(np.eye(3), np.asarray(spec.base_position, dtype=float)))
        self.body = p.loadURDF(str(spec.urdf_path), pos, quat, useFixedBase=True, flags=_FLAGS,
                               physicsClientId=client)
        self.index = BodyIndex.read(client, self.body)
        for a, b in spec.disabled_collision_links:
            p.setCollisionFilterPair(self.body, self.body, self.index.link(a), self.index.link(b), 0,
                                     physicsClientId=client)
        self.arm = [self.index.joint(j) for j in spec.arm_joints]
        self.fingers = [self.index.joint(j) for j in spec.finger_joints]
        self.tcp = self.index.link(spec.tcp_frame)
        pads = spec.gripper.pad_links if spec.gripper else ()
        self.pads = [self.index.link(name) for name in pads]
        self._tau_max = np.asarray(spec.limits.torque, dtype=float)
        self._tau_min = -self._tau_max
        self.set_torques(np.zeros(spec.dof))
        # the joints start with holding velocity motors: free them so torques act alone
        p.setJointMotorControlArray(self.body, self.arm, p.VELOCITY_CONTROL, forces=[0.0] * len(self.arm),
                                    physicsClientId=client)

    def reset(self, q: np.ndarray | None = None, width: float | None = None) -> None:
        q = np.asarray(self.spec.home if q is None else q, dtype=float)
        for j, v in zip(self.arm, q):
            p.resetJointState(self.body, j, float(v), 0.0, physicsClientId=self.client)
        self.set_torques(np.zeros(self.spec.dof))
        if self.spec.gripper:
            w = self.spec.gripper.max_width if width is None else width
            for j in self.fingers:
                p.resetJointState(self.body, j, w / len(self.fingers), 0.0, physicsClientId=self.client)
            self.command_gripper(w)

    def set_torques(self, tau: np.ndarray) -> None:
        """Held (and re-sent every physics step, PyBullet forgets them) until the next command."""
        # np.clip's own result, without its Python-level dispatch (this runs every physics step)
        self._tau = np.minimum(np.maximum(np.asarray(tau, dtype=float), self._tau_min), self._tau_max)
        self._forces = self._tau.tolist()

    def apply_torques(self) -> None:
        p.setJointMotorControlArray(self.body, self.arm, p.TORQUE_CONTROL, forces=self._forces,
                                    physicsClientId=self.client)

    def command_gripper(self, width: float, force: float | None = None) -> None:
        g = self.spec.gripper
        if g is None:
            return
        width = float(np.clip(width, 0.0, g.max_width))
        n = len(self.fingers)
        p.setJointMotorControlArray(self.body, self.fingers, p.POSITION_CONTROL, targetPositions=[width / n] * n,
                                    forces=[g.force if force is None else force] * n, physicsClientId=self.client)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        q, dq, _, _ = zip(*p.getJointStates(self.body, self.arm, physicsClientId=self.client))
        return np.array(q), np.array(dq)

    def joint_positions(self) -> list[float]:
        """Arm then finger joint positions (what a copy of the robot needs to look the same)."""
        return [s[0] for s in p.getJointStates(self.body, self.arm + self.fingers, physicsClientId=self.client)]

    def pose(self, positions: list[float]) -> None:
        """Teleport arm and fingers to :meth:`joint_positions`' values (no physics: a picture's copy)."""
        for j, q in zip(self.arm + self.fingers, positions, strict=True):
            p.resetJointState(self.body, j, q, physicsClientId=self.client)

    def gripper_width(self) -> float:
        return float(sum(s[0] for s in p.getJointStates(self.body, self.fingers, physicsClientId=self.client)))

    def link_pose(self, link: int) -> pin.SE3:
        state = p.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
        return pb_to_se3(state[4], state[5])

    def tcp_pose(self) -> pin.SE3:
        return self.link_pose(self.tcp)
