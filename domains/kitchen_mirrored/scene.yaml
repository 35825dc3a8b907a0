# Kitchen, mirrored: the kitchen (domains/kitchen/scene.yaml) reflected in the robot's mid-line (y -> -y):
# the cabinet on the robot's LEFT (y = +0.10..+0.20) with its door hinged on the LEFT. A composition family
# (docs/scenes.md, `cip-tamp bench composition`): the hinge side is the only thing that changes.
#
# Why the whole scene mirrored and not only the hinge: a left hinge on the kitchen's right-hand cabinet
# swings the open door into the space in front of the robot base, where the forearm works (the kitchen's
# comment); mirrored, the door swings out to the left edge of the workspace, as the kitchen's does to the
# right, so reach and collisions are the kitchen's mirror image and only the skill's frame is tested. The
# Panda is nearly symmetric about its first joint (its limits are +-2.9 rad), so every handle the kitchen
# reaches is reachable here (checked with the IK of tests/test_scene.py, tests/test_families.py).
# Sizes, catch and everything else: the kitchen's, and the kitchen's comments say why.
name: kitchen_mirrored
description: The kitchen mirrored, the cabinet on the robot's left and its door hinged on the left.
objects:
  - name: cabinet1
    pose: {x: [0.60, 0.70], y: [0.10, 0.20], z: [0.30, 0.35], yaw_deg: [-10.0, 10.0]}
    cabinet:
      width: 0.30
      height: 0.30
      depth: 0.35
      wall: 0.015
      mass: 10.0
      door:
        name: door1
        hinge: left
        width: 0.33
        height: 0.33
        thickness: 0.02
        mass: 2.0
        range_deg: [0.0, 105.0]
        handle: {shape: box, thickness: 0.02, length: 0.10, standoff: 0.04, mass: 0.1}
        handle_height: 0.24
        handle_inset: 0.04
        damping: 0.2
        friction: 0.1
        catch: {angle_deg: 3.0, torque: 10.0}
      drawer:
        name: drawer1
        grip: vertical
        width: 0.20
        height: 0.14
        depth: 0.28
        travel: 0.25
        elevation: 0.15
        mass: 1.0
        handle: {shape: bar, thickness: 0.02, length: 0.10, standoff: 0.03, mass: 0.1}
        gap: 0.007
        damping: 2.0
        friction: 1.0
