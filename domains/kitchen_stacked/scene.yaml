# Two kitchens stacked: cabinet2 on top of cabinet1, both on the robot's right as the kitchen's is.
# Goal: both drawers open (4 steps). A composition family (docs/scenes.md, `cip-tamp bench composition`).
#
# Why these ranges:
# - Each cabinet is the kitchen's (domains/kitchen/scene.yaml says why), written once below.
# - Heights: the kitchen's handles are ~0.24 m above its base, so the lower base at 0.22-0.24 m puts its
#   handles at ~0.46-0.48 m and the upper base at 0.58-0.60 m puts them at ~0.82-0.84 m; the 0.33 m tall
#   carcasses leave 1-5 cm between the two. Why not lower: the kitchen found heads to its drawer hard with
#   handles at 0.39-0.45 m (6 of 15 plans); why not higher: the upper door 80 % open, the hardest handle
#   here, is reached by 14 of 36 grasps of the IK check at these heights.
# - x, y each drawn on their own within 4 cm, yaw +-3 deg: a stack is aligned but not exactly; the gap
#   in height keeps them apart whatever the draw (cip_tamp/scene/clearance.py: none of 200 seeds clash).
# - Reach: every handle closed and 80 % open has IK solutions (tests/test_families.py); the upper door
#   80 % open is the hardest.
name: kitchen_stacked
description: Two kitchen cabinets, one on top of the other; open both drawers.
objects:
  - name: cabinet1
    pose: {x: [0.62, 0.66], y: [-0.17, -0.13], z: [0.22, 0.24], yaw_deg: [-3.0, 3.0]}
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
    pose: {x: [0.62, 0.66], y: [-0.17, -0.13], z: [0.58, 0.60], yaw_deg: [-3.0, 3.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door2}
      drawer: {<<: *drawer, name: drawer2}
