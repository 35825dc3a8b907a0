"""Finger-pad tactile sensing from contact points: normal force binned into taxels along each pad.

Why binning along the pad: it tells a policy *where* along the finger the contact is (tip or root),
which a single force sum cannot; the taxels span the pad link's collision geometry along its z axis.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pybullet as p
import trimesh

from cip_tamp.world.convert import pb_to_se3


class TactileReading(NamedTuple):
    taxels: np.ndarray  # (fingers, taxels) normal force (N)

    @property
    def normal_force(self) -> np.ndarray:
        """Total normal force per finger."""
        return self.taxels.sum(axis=1)


def _pad_span(client: int, body: int, link: int) -> tuple[float, float]:
    """Extent of the pad link's collision geometry along the link's z (mesh or primitive)."""
    inertial = pb_to_se3(*p.getDynamicsInfo(body, link, physicsClientId=client)[3:5])
    zs = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
        X_LC = inertial * pb_to_se3(shape[5], shape[6])  # shape frames are given in the inertial frame
        if shape[2] == p.GEOM_MESH:
            vertices = trimesh.load(shape[4].decode(), force="mesh").vertices * np.asarray(shape[3])
        else:  # box/sphere/capsule/cylinder: a bounding cube of the largest dimension is enough here
            half = max(shape[3]) / 2
            vertices = np.array(np.meshgrid(*[[-half, half]] * 3)).reshape(3, -1).T
        zs.append((vertices @ X_LC.rotation.T + X_LC.translation)[:, 2])
    z = np.concatenate(zs)
    return float(z.min()), float(z.max())


class TactileSensor:
    def __init__(self, client: int, body: int, pads: list[int], taxels: int) -> None:
        self.client, self.body, self.pads, self.n = client, body, pads, taxels
        self.spans = [_pad_span(client, body, link) for link in pads]

    def read(self) -> TactileReading:
        out = np.zeros((len(self.pads), self.n))
        for i, (link, (z0, z1)) in enumerate(zip(self.pads, self.spans)):
            contacts = [c for c in p.getContactPoints(bodyA=self.body, linkIndexA=link, physicsClientId=self.client)
                        if c[2] != self.body and c[9] > 0.0]
            if not contacts:
                continue
            state = p.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
            X_LW = pb_to_se3(state[4], state[5]).inverse()
            z = (np.array([c[5] for c in contacts]) @ X_LW.rotation.T + X_LW.translation)[:, 2]
            bins = np.clip(((z - z0) / (z1 - z0) * self.n).astype(int), 0, self.n - 1)
            np.add.at(out[i], bins, [c[9] for c in contacts])
        return TactileReading(out)
