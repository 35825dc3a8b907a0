# Two kitchens side by side: cabinet1 on the robot's right, cabinet2 on its left, both doors hinged on
# the right as in a row of kitchen cabinets. Goal: both drawers open (4 steps). A composition family
# (docs/scenes.md, `cip-tamp bench composition`).
#
# Why these ranges:
# - Each cabinet is the kitchen's (sizes, handles, catch, height: domains/kitchen/scene.yaml says why),
#   written once below (YAML anchors) and named door2/drawer2 in the second.
# - Centres 0.38-0.46 m apart across y (carcasses 0.33 m wide: a gap of 5 cm or more). The left door,
#   open to its 105 deg stop, reaches 8.5 cm past its hinge, 0.3 m in front of the right cabinet, where
#   the right door swings: checked with cip_tamp/scene/clearance.py (every part closed, half and fully
#   open, 1 cm margin), 0.36 m left cabinet2's open door within 1 cm of door1 half open in 1 of 200
#   seeds, 0.38 m in none of 300.
# - x 0.62-0.66 m and yaw +-3 deg, narrower than the kitchen's: a row shares its front line, and
#   neighbours turned towards each other would close the gap (0.365 m deep: 3 deg turns a back corner 2 cm).
# - Both hinges on the right, so the left cabinet's open door stands in front of the robot's mid-line
#   and of the right cabinet: an obstacle for the next head (issue #28), which this family measures;
#   a mirrored hinge is a family of its own (kitchen_mirrored).
# - The price, kept: cabinet2's door open past 65-85 deg (beta needs 84) is in the Panda's home posture
#   (x 0.62-0.66, y 0.20-0.24 m). Home stays clear of it at every angle to the 105 deg stop only with
#   cabinet2 at y >= 0.36 m and x >= 0.66 m, or y >= 0.40 m: 0.56 m or more from cabinet1, its door in
#   front of neither the mid-line nor cabinet1, which is what this family measures. The executor does
#   not go home between steps (each head starts where the last retreat ended); it goes home only when no
#   head plans from there, to recover after a failed grasp, and at the end of the run (which, failing,
#   does not fail the goal: 10 of 10 scenes composed, cip-tamp bench composition).
# - Reach: the Panda's IK reaches every handle, closed and 80 % open (tests/test_families.py).
name: kitchen_side_by_side
description: Two kitchen cabinets side by side in front of the robot; open both drawers.
objects:
  - name: cabinet1
    pose: {x: [0.62, 0.66], y: [-0.22, -0.18], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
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
    pose: {x: [0.62, 0.66], y: [0.20, 0.24], z: [0.30, 0.35], yaw_deg: [-3.0, 3.0]}
    cabinet:
      <<: *cabinet
      door: {<<: *door, name: door2}
      drawer: {<<: *drawer, name: drawer2}
