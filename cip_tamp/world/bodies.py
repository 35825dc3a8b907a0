"""Name → PyBullet index maps for one loaded multibody (PyBullet only speaks indices)."""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from cip_tamp.errors import UnknownNameError


@dataclass(frozen=True)
class BodyIndex:
    body: int
    joints: dict[str, int]
    links: dict[str, int]  # link name → index of the joint that carries it (-1: base)
    link_names: dict[int, str]

    @classmethod
    def read(cls, client: int, body: int) -> BodyIndex:
        joints, links = {}, {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        return cls(body, joints, links, {i: n for n, i in links.items()})

    def joint(self, name: str) -> int:
        if name not in self.joints:
            raise UnknownNameError("joint", name, list(self.joints))
        return self.joints[name]

    def link(self, name: str) -> int:
        if name not in self.links:
            raise UnknownNameError("link", name, list(self.links))
        return self.links[name]
