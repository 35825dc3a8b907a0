"""A light copy of a world for pictures: the same scene, the robot drawn with its collision meshes.

Why: TinyRenderer spends ~25 ms of every frame transforming the Panda's visual meshes (1-2 MB of OBJ a
link; the collision meshes are ~20x smaller), whatever the image size, and that made a recorded run
several times slower than the run. The perception cameras must keep seeing the real visuals, so the
light robot lives in a PyBullet client of its own, posed from the real world before each picture.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from cip_tamp.world.world import World

SHADES = ("0.93 0.93 0.91 1", "0.62 0.63 0.66 1")  # alternate links, so neighbours stay apart


def light_urdf(path: Path) -> str:
    """``path``'s URDF with every link's visuals replaced by its collision geometry in plain greys, and
    mesh files made absolute (resolved against the URDF's folder, as PyBullet does)."""
    tree = ET.parse(path)
    for mesh in tree.getroot().iter("mesh"):
        name = mesh.get("filename", "").removeprefix("package://")
        mesh.set("filename", str(name if os.path.isabs(name) else path.parent / name))
    for k, link in enumerate(tree.getroot().iter("link")):
        collisions = link.findall("collision")
        if not collisions:
            continue
        for visual in link.findall("visual"):
            link.remove(visual)
        for collision in collisions:
            visual = copy.deepcopy(collision)
            visual.tag = "visual"
            for material in visual.findall("material"):
                visual.remove(material)
            ET.SubElement(ET.SubElement(visual, "material", name=f"shade{k % 2}"), "color", rgba=SHADES[k % 2])
            link.append(visual)
    return ET.tostring(tree.getroot(), encoding="unicode")


class StandIn:
    """The stand-in world; :meth:`pose_like` copies the robot's and every object's joint positions."""

    def __init__(self, world: World) -> None:
        fd, urdf = tempfile.mkstemp(suffix=".urdf")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(light_urdf(world.robot.spec.urdf_path))
            spec = dataclasses.replace(world.robot.spec, urdf=urdf)
            self.world = World(world.scene, spec, world.config)
        finally:
            os.unlink(urdf)

    def pose_like(self, world: World) -> World:
        self.world.robot.pose(world.robot.joint_positions())
        for name, obj in world.objects.items():
            for joint, q in obj.joint_positions().items():
                self.world.objects[name].set_joint(joint, q)
        return self.world

    def close(self) -> None:
        self.world.close()
