"""Perception: segmented, merged point clouds of a part, and GPD-style grasp candidates on them."""

from cip_tamp.perception.candidates import (
    CandidateConfig,
    CandidateSet,
    GraspCandidate,
    local_frame,
    sample_candidates,
)
from cip_tamp.perception.cloud import (
    CloudConfig,
    PartCloud,
    PerceptionError,
    estimate_normals,
    perceive_part,
    voxel_downsample,
)
from cip_tamp.perception.gripper import ConvexPiece, GripperModel, gripper_model
from cip_tamp.perception.obstacles import SceneObstacles

__all__ = [
    "CandidateConfig", "CandidateSet", "CloudConfig", "ConvexPiece", "GraspCandidate", "GripperModel", "PartCloud",
    "PerceptionError", "SceneObstacles", "estimate_normals", "gripper_model", "local_frame", "perceive_part",
    "sample_candidates", "voxel_downsample",
]
