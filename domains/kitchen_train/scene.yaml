# Kitchen, training over hinge sides: the kitchen's cabinet (domains/kitchen/scene.yaml, the same poses and
# sizes) with door1's hinge drawn per seed, left or right, so one open_door trained here serves both
# (in the part frame, mirrored for the hinge side: docs/learning.md, "The part frame").
# domain.pddl and predicates.yaml are links to the kitchen's; train its skills with the kitchen's definitions:
#   cip-tamp train --domain kitchen_train --skill open_door --definitions domains/kitchen/skills.yaml ...
extends: kitchen
name: kitchen_train
description: The kitchen cabinet with door1 hinged on the left or the right (drawn per seed), for training.
objects:
  - name: cabinet1
    pose: {x: [0.60, 0.70], y: [-0.20, -0.10], z: [0.30, 0.35], yaw_deg: [-10.0, 10.0]}
    cabinet:
      width: 0.30
      height: 0.30
      depth: 0.35
      wall: 0.015
      mass: 10.0
      door:
        name: door1
        hinge: [left, right]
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
