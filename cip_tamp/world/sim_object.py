"""One scene object in PyBullet: loaded from the URDF generated from its articulation model."""

from __future__ import annotations

import itertools
import os
import tempfile

import pinocchio as pin
import pybullet as p

from cip_tamp.scene import Part, SceneObject, to_urdf
from cip_tamp.world.bodies import BodyIndex
from cip_tamp.world.convert import pb_to_se3, se3_to_pb
from cip_tamp.world.drives import JointDrive


def load_urdf_string(client: int, urdf: str, X_WB: pin.SE3, flags: int, fixed: bool = True) -> int:
    """PyBullet loads files only: write a temporary one and remove it at once (safe after loading)."""
    fd, path = tempfile.mkstemp(suffix=".urdf")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(urdf)
        pos, quat = se3_to_pb(X_WB)
        return p.loadURDF(path, pos, quat, useFixedBase=fixed, flags=flags, physicsClientId=client)
    finally:
        os.unlink(path)


class SimObject:
    """A loaded articulated object: joint drives (friction, catch) and the declared self-collisions."""

    def __init__(self, client: int, obj: SceneObject) -> None:
        self.client, self.scene_object = client, obj
        art = obj.articulation
        flags = p.URDF_USE_INERTIA_FROM_FILE | (p.URDF_USE_SELF_COLLISION if art.collide_pairs else 0)
        self.body = load_urdf_string(client, to_urdf(art), obj.X_WO, flags)
        self.index = BodyIndex.read(client, self.body)
        self._filter_self_collisions()
        parts = {pt.joint: pt for pt in art.parts}
        self.drives = [JointDrive(client, self.body, self.index.joint(j.name), j, parts.get(j.name))
                       for j in art.movable_joints]
        for d in self.drives:
            d.reset()

    @property
    def name(self) -> str:
        return self.scene_object.name

    def _filter_self_collisions(self) -> None:
        """Self-collision on means every non-adjacent pair collides; keep only the declared pairs."""
        wanted = {frozenset(pr) for pr in self.scene_object.articulation.collide_pairs}
        if not wanted:
            return
        for a, b in itertools.combinations(self.index.links, 2):
            enable = frozenset((a, b)) in wanted
            p.setCollisionFilterPair(self.body, self.body, self.index.links[a], self.index.links[b], int(enable),
                                     physicsClientId=self.client)

    def part(self, name: str) -> Part:
        return self.scene_object.articulation.part(name)

    def joint_state(self, joint: str) -> tuple[float, float]:
        q, dq = p.getJointState(self.body, self.index.joint(joint), physicsClientId=self.client)[:2]
        return q, dq

    def set_joint(self, joint: str, q: float, dq: float = 0.0) -> None:
        p.resetJointState(self.body, self.index.joint(joint), q, dq, physicsClientId=self.client)
        for d in self.drives:
            d.reset()

    def joint_positions(self) -> dict[str, float]:
        return {d.joint.name: self.joint_state(d.joint.name)[0] for d in self.drives}

    def link_pose(self, link: str) -> pin.SE3:
        """``X_WL`` of a link frame as PyBullet has it (float32 precision)."""
        i = self.index.link(link)
        if i == -1:  # PyBullet reports the base's inertial frame
            X_WI = pb_to_se3(*p.getBasePositionAndOrientation(self.body, physicsClientId=self.client))
            X_LI = pb_to_se3(*p.getDynamicsInfo(self.body, -1, physicsClientId=self.client)[3:5])
            return X_WI * X_LI.inverse()
        state = p.getLinkState(self.body, i, computeForwardKinematics=True, physicsClientId=self.client)
        return pb_to_se3(state[4], state[5])

    def update_drives(self) -> None:
        for d in self.drives:
            d.update()
