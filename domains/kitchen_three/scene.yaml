# Three kitchens in a row: cabinet3 on the robot's left, cabinet2 straight ahead, cabinet1 on the right,
# turned 17-23 deg to face the robot; every door hinged on the right. Goal: every drawer open (6 steps).
# A composition family (docs/scenes.md, `cip-tamp bench composition`).
#
# Why these ranges:
# - Each cabinet is the kitchen's (domains/kitchen/scene.yaml says why), written once below.
# - The row spans y = -0.7..+0.6 m, as far as the arm reaches at the kitchen's height: the right-hand
#   cabinet is turned towards the robot for the reason kitchen_two_right's is (its door handle 80 % open
#   is out of reach otherwise; turned, 16 of 36 grasps reach it).
# - Spacing: centres 0.38-0.46 m apart (left, middle) and 0.46-0.54 m (middle, turned right-hand one),
#   kitchen_side_by_side's and kitchen_two_right's gaps, for their reasons (an open door reaches 8.5 cm
#   past its hinge): cip_tamp/scene/clearance.py finds no part of one within 1 cm of another cabinet in
#   200 seeds; with the left pair 0.36-0.44 m apart, 2 of 200 clashed.
# - Reach: every handle closed and 80 % open has IK solutions (tests/test_families.py).
name: kitchen_three
description: Three kitchen cabinets in a row in front of the robot, the right-hand one turned to face it; open every drawer.
objects:
  - name: cabinet1
    pose: {x: [0.58, 0.62], y: [-0.52, -0.48], z: [0.30, 0.35], yaw_deg: [-23.0, -17.0]}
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
    pose: {x: [0.62, 0.66], y: [-0.02, 0.02], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door2}
      drawer: {<<: *drawer, name: drawer2}
  - name: cabinet3
    pose: {x: [0.62, 0.66], y: [0.40, 0.44], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door3}
      drawer: {<<: *drawer, name: drawer3}
