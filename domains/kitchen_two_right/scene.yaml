# Two kitchens on the robot's right: cabinet1 where the kitchen's stands (just right of the mid-line),
# cabinet2 further right, turned 17-23 deg to face the robot; both doors hinged on the right. Goal: both
# drawers open (4 steps). A composition family (docs/scenes.md, `cip-tamp bench composition`).
#
# Why these ranges:
# - Each cabinet is the kitchen's (domains/kitchen/scene.yaml says why), written once below.
# - cabinet2 turned towards the robot: square to the x axis at y = -0.5 m, its door 80 % open (the
#   success threshold) put the handle at (0.28, -0.70) m, where no grasp of the reach check had an IK
#   solution; turned by 20 deg its hinge comes forward and 8-12 of 36 grasps (the approach turned 0.6-1.2
#   rad about the bar) reach it.
# - Turned, its front corner comes towards cabinet1's door swing: cabinet1's door open to its 105 deg
#   stop reaches 8.5 cm past its hinge, 0.3 m out. Centres 0.46-0.54 m apart across y keep every part,
#   closed, half or fully open, 1 cm clear of the other cabinet in 200 of 200 seeds
#   (cip_tamp/scene/clearance.py); 0.43-0.51 m clashed in 3 of 100 (door1 at its stop, door2 half open).
# - Reach: every handle closed and 80 % open has IK solutions (tests/test_families.py).
name: kitchen_two_right
description: Two kitchen cabinets on the robot's right, the outer one turned to face it; open both drawers.
objects:
  - name: cabinet1
    pose: {x: [0.62, 0.66], y: [-0.12, -0.08], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
    cabinet: &cabinet
      width: 0.30
      height: 0.30
      depth: 0.35
      wall: 0.015
      mass: 10.0
      door: &door
        name: door1
        hinge: right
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
      drawer: &drawer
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
  - name: cabinet2
    pose: {x: [0.58, 0.62], y: [-0.62, -0.58], z: [0.30, 0.35], yaw_deg: [-23.0, -17.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door2}
      drawer: {<<: *drawer, name: drawer2}
