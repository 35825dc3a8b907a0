# Door: one cabinet door to learn opening on (no drawer). Same frame conventions and placement
# reasoning as the kitchen (hinge right, cabinet to the robot's right); sizes and the handle height vary
# so a skill generalises across doors.
# The cabinet stands as high as the kitchen's (base 0.30-0.35 m, handles 0.50-0.61 m), as the paper
# drawer's does. At 0.15-0.20 m (handles 0.35-0.46 m) `cip` (no demonstrations) learned the swing in 0
# of 3 seeds within 300 episodes, with one-step or 3-step returns; raised, in 2 of 3 either way
# (docs/learning.md).
name: door
description: A cabinet with one hinged door (door1) held by a magnetic catch.
objects:
  - name: cabinet1
    pose: {x: [0.60, 0.70], y: [-0.20, -0.10], z: [0.30, 0.35], yaw_deg: [-10.0, 10.0]}
    cabinet:
      width: [0.28, 0.32]
      height: 0.30
      depth: 0.35
      door:
        name: door1
        hinge: right
        width: [0.31, 0.35]
        height: [0.32, 0.34]
        mass: [1.5, 2.5]
        handle: {shape: box, thickness: 0.02, length: [0.08, 0.12], standoff: 0.04}
        handle_height: [0.20, 0.26]
        catch: {angle_deg: 3.0, torque: 10.0}
