# Kitchen, resized parts: the kitchen's cabinet (domains/kitchen/scene.yaml) with its door and drawer
# sizes drawn +-15 % about the kitchen's (door 0.28-0.38 m wide and tall, drawer 0.17-0.23 m wide and
# 0.12-0.16 m tall) and the handles at other heights (the door's 0.18-0.23 m above its bottom edge, the
# drawer's from its elevation 0.06-0.13 m: its bar centred 0.14-0.23 m above the carcass's base). A
# composition family (docs/scenes.md, `cip-tamp bench composition`): placement and hinge are the kitchen's.
#
# Why these ranges:
# - The carcass keeps the kitchen's size, so every draw fits (the sizes are drawn each on their own): the
#   widest drawer leaves 3.5 cm each side in the 0.30 m carcass (the physics notes' probe used 3 cm), the
#   highest (0.13 + 0.16 m) stays under its 0.30 m inside height.
# - A narrower door (0.28 m) still covers the drawer handle at the carcass centre (its free edge is 11.5 cm
#   past the centre), so it still blocks the drawer; a wider one (0.38 m) overhangs the carcass by 5 cm.
# - The door handle, a 0.10 m bar centred at its height, ends at most 0.28 m above the door's bottom
#   edge, within the lowest door (0.28 m).
# - Drawer depth and travel stay the kitchen's (0.28 m, 0.25 m): the carcass is 0.35 m deep and the
#   front is recessed 4.7 cm, so a deeper drawer would not fit, and 'open' is 0.8 of the travel.
# - Reach: every handle closed and 80 % open has IK solutions (tests/test_families.py).
name: kitchen_resized
description: The kitchen's cabinet with its door and drawer resized (+-15 %) and their handles moved up and down.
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
        hinge: right
        width: [0.28, 0.38]
        height: [0.28, 0.38]
        thickness: 0.02
        mass: 2.0
        range_deg: [0.0, 105.0]
        handle: {shape: box, thickness: 0.02, length: 0.10, standoff: 0.04, mass: 0.1}
        handle_height: [0.18, 0.23]
        handle_inset: 0.04
        damping: 0.2
        friction: 0.1
        catch: {angle_deg: 3.0, torque: 10.0}
      drawer:
        name: drawer1
        grip: vertical
        width: [0.17, 0.23]
        height: [0.12, 0.16]
        depth: 0.28
        travel: 0.25
        elevation: [0.06, 0.13]
        mass: 1.0
        handle: {shape: bar, thickness: 0.02, length: 0.10, standoff: 0.03, mass: 0.1}
        gap: 0.007
        damping: 2.0
        friction: 1.0
