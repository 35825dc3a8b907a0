"""The hand and open fingers as convex pieces in the TCP frame, and the closing region between them.

Why built here from the URDF's collision meshes (hulls, as PyBullet collides them): perception sits
below the motion layer, and a grasp candidate must be checked against the cloud before any IK exists.
Each piece is both half-spaces (exact point-in-hull tests against thousands of cloud points) and an
fcl convex (tests against the scene's primitives). The closing region is the box the finger pads
sweep when they close: measured from the pads' inner faces, not typed in.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path

import fcl
import numpy as np
import pinocchio as pin
import trimesh
from scipy.spatial import cKDTree

from cip_tamp.errors import CipTampError
from cip_tamp.robot import RobotModel, RobotSpec

_PAD_FACE = 0.002  # hull vertices within this of a finger's innermost plane form its pad (m)


@dataclass(frozen=True, eq=False)
class ConvexPiece:
    """One convex hull in the TCP frame: ``planes`` rows (n, d) with n·x <= d inside."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    planes: np.ndarray

    @property
    def centre(self) -> np.ndarray:
        return (self.vertices.min(axis=0) + self.vertices.max(axis=0)) / 2

    @property
    def radius(self) -> float:
        return float(np.max(np.linalg.norm(self.vertices - self.centre, axis=1)))

    def fcl_geometry(self) -> fcl.Convex:
        faces = np.hstack([np.full((len(self.faces), 1), 3), self.faces]).ravel()
        return fcl.Convex(self.vertices, len(self.faces), faces)


@dataclass(frozen=True, eq=False)
class GripperModel:
    """Hand and fingers (open to ``max_width``) in the TCP frame G; the approach is +z, closing is y."""

    pieces: tuple[ConvexPiece, ...]
    closing_min: np.ndarray  # (3,) corner of the closing region in G
    closing_max: np.ndarray
    max_width: float

    @cached_property
    def fcl_geometries(self) -> tuple[fcl.Convex, ...]:
        """The pieces as fcl convexes (built once)."""
        return tuple(p.fcl_geometry() for p in self.pieces)

    def in_closing_region(self, p_G: np.ndarray) -> np.ndarray:
        """Mask of points (N, 3, gripper frame) between the finger pads."""
        return np.all((p_G >= self.closing_min) & (p_G <= self.closing_max), axis=1)

    def touches(self, tree: cKDTree, X_WG: pin.SE3, margin: float = 0.0) -> bool:
        """Is any point of ``tree`` (world frame) inside a piece inflated by ``margin``, the gripper at ``X_WG``?

        Only the points within each piece's bounding sphere and box are tested against its half-spaces."""
        for piece in self.pieces:
            idx = tree.query_ball_point(X_WG.act(piece.centre), piece.radius + margin)
            if idx:
                p_G = (tree.data[idx] - X_WG.translation) @ X_WG.rotation
                p_G = p_G[np.all((p_G >= piece.vertices.min(axis=0) - margin)
                                 & (p_G <= piece.vertices.max(axis=0) + margin), axis=1)]
                if np.any(np.all(p_G @ piece.planes[:, :3].T - piece.planes[:, 3] <= margin, axis=1)):
                    return True
        return False


def _piece(name: str, vertices: np.ndarray) -> ConvexPiece:
    hull = trimesh.Trimesh(vertices=vertices).convex_hull
    normals = np.asarray(hull.face_normals)
    offsets = np.einsum("fi,fi->f", normals, np.asarray(hull.vertices)[hull.faces[:, 0]])
    return ConvexPiece(name, np.asarray(hull.vertices, dtype=float), np.asarray(hull.faces),
                       np.column_stack([normals, offsets]))


def _hand_frame(robot: RobotModel, frames_with_geometry: set[int]) -> int:
    """The first frame at or above the TCP that carries collision geometry: the hand."""
    f = robot.tcp_frame_id
    while f not in frames_with_geometry:
        if f == 0:
            raise CipTampError(f"robot '{robot.spec.name}': no collision geometry at or above the TCP frame")
        f = robot.model.frames[f].parentFrame
    return f


@lru_cache(maxsize=4)
def _build(spec: RobotSpec) -> GripperModel:
    if spec.gripper is None or not spec.gripper.pad_links:
        raise CipTampError(f"robot '{spec.name}' has no gripper with pad_links; grasp candidates need both")
    robot = RobotModel(spec)  # fingers open (max_width)
    urdf = Path(spec.urdf_path)
    gmodel = pin.buildGeomFromUrdf(robot.model, str(urdf), pin.GeometryType.COLLISION, package_dirs=[str(urdf.parent)])
    gdata = pin.GeometryData(gmodel)
    q = robot.full_q(np.asarray(spec.home))
    pin.framesForwardKinematics(robot.model, robot.data, q)
    pin.updateGeometryPlacements(robot.model, robot.data, gmodel, gdata)
    hand = _hand_frame(robot, {go.parentFrame for go in gmodel.geometryObjects})
    pads = {robot.model.getFrameId(n) for n in spec.gripper.pad_links}
    X_GW = robot.data.oMf[robot.tcp_frame_id].inverse()
    pieces, pad_pieces = [], []
    for go, X_WM in zip(gmodel.geometryObjects, gdata.oMg):
        if go.parentFrame != hand and go.parentFrame not in pads:
            continue
        X_GM = X_GW * X_WM
        v = np.asarray(trimesh.load(go.meshPath, force="mesh").vertices) * np.asarray(go.meshScale)
        piece = _piece(go.name, v @ X_GM.rotation.T + X_GM.translation)
        pieces.append(piece)
        if go.parentFrame in pads:
            pad_pieces.append(piece)
    # each pad: the finger's hull vertices nearest the closing axis (y = 0)
    inner = [p.vertices[np.abs(p.vertices[:, 1]) <= np.abs(p.vertices[:, 1]).min() + _PAD_FACE] for p in pad_pieces]
    lo = np.max([f.min(axis=0) for f in inner], axis=0)
    hi = np.min([f.max(axis=0) for f in inner], axis=0)
    gap = min(float(np.abs(f[:, 1]).min()) for f in inner)
    lo[1], hi[1] = -gap, gap
    return GripperModel(tuple(pieces), lo, hi, spec.gripper.max_width)


def gripper_model(spec: RobotSpec) -> GripperModel:
    """The gripper of ``spec`` (cached: loading the meshes takes a fraction of a second)."""
    return _build(spec)
