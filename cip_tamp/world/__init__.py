"""The PyBullet world built from a scene: the only subpackage that imports pybullet."""

import cip_tamp.world._quiet_import  # noqa: F401  (first: silences pybullet's import banner)
from cip_tamp.world.camera import RGBD, CameraSpec
from cip_tamp.world.convert import pb_to_se3, se3_to_pb
from cip_tamp.world.tactile import TactileReading
from cip_tamp.world.world import Contact, Observation, Proprioception, World, WorldConfig

__all__ = ["RGBD", "CameraSpec", "Contact", "Observation", "Proprioception", "TactileReading", "World",
           "WorldConfig", "pb_to_se3", "se3_to_pb"]
