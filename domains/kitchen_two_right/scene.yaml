# Two kitchens on the robot's right: cabinet1 where the kitchen's stands (just right of the mid-line),
# cabinet2 further right, turned 27-33 deg to face the robot; both doors hinged on the right. Goal: both
# drawers open (4 steps). A composition family (docs/scenes.md, `cip-tamp bench composition`).
#
# Why these ranges:
# - Each cabinet is the kitchen's (domains/kitchen/scene.yaml says why), written once below.
# - cabinet2 turned towards the robot, as far as the shipped open_door's grasps reach: its 12 grasps
#   (approach turned at most 0.4 rad about the bar) held rigidly as the door opens (the reach check,
#   cip_tamp/tamp/travel_reach.py) follow door2's handle only to 0.6 of its travel (beta needs 0.8) with
#   cabinet2 turned 17 deg at x 0.58-0.62, y -0.56 to -0.62 m, or 23 deg at y -0.60 m and further out
#   (turned 17-23 deg, 0 of 10 scenes ran); turned 27-33 deg they follow it to 0.8 at every corner of
#   these ranges (turned 27 deg at y -0.64 m: 0.6 again). The
#   Panda itself reaches further: turned 20 deg, grasps with the approach turned 0.6-1.2 rad follow door2 to
#   0.8 (IK, 300 iterations), so the limit there was the skill's grasp set, not the arm.
# - Turned, its front corner comes towards cabinet1's door swing: cabinet1's door open to its 105 deg
#   stop reaches 8.5 cm past its hinge, 0.3 m out. Turned 27-33 deg with cabinet1 at y -0.12 to -0.08 m,
#   7 of 200 seeds came within 1 cm; cabinet1 2 cm further left (y -0.10 to -0.06 m) none of 300
#   (cip_tamp/scene/clearance.py, every part closed, half or fully open).
# - Reach: every handle closed and 80 % open has IK solutions (tests/test_families.py).
name: kitchen_two_right
description: Two kitchen cabinets on the robot's right, the outer one turned to face it; open both drawers.
objects:
  - name: cabinet1
    pose: {x: [0.62, 0.66], y: [-0.10, -0.06], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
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
    pose: {x: [0.58, 0.62], y: [-0.62, -0.58], z: [0.30, 0.35], yaw_deg: [-33.0, -27.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door2}
      drawer: {<<: *drawer, name: drawer2}
