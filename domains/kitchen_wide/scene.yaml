# Kitchen, wide placement: the kitchen's cabinet (domains/kitchen/scene.yaml) anywhere in a box twice the
# kitchen's: +-10 cm about its centre (x 0.55-0.75 m, y -0.25..-0.05 m) and yaw +-20 deg, where the
# kitchen's is +-5 cm and +-10 deg (issue #28: "cabinet placement across the reachable workspace in front
# of the robot (+-10 cm, yaw +-20 deg)"). A composition family (docs/scenes.md, `cip-tamp bench
# composition`): only the placement changes; sizes, hinge and everything else are the kitchen's.
#
# Why not wider: reach. At the corners of this box the IK check (tests/test_families.py; grasps turned up
# to 1.2 rad about the bar, level or pitched 0.3 rad) still reaches every handle closed and 80 % open, but
# the door 80 % open at x 0.75, y -0.25, yaw +20 deg (front turned away from the robot) only with the
# approach turned 0.9-1.2 rad about the bar (6 of 54 grasps; the +-0.5 rad of tests/test_scene.py reach
# none). Moved 5 cm to the left (y -0.20..0.00), the box left that door at x 0.75, y -0.20, yaw +20 deg
# with none of the narrow set either, so it stays centred on the kitchen's.
name: kitchen_wide
description: The kitchen's cabinet placed anywhere in front of the robot's right half (+-10 cm, +-20 deg).
objects:
  - name: cabinet1
    pose: {x: [0.55, 0.75], y: [-0.25, -0.05], z: [0.30, 0.35], yaw_deg: [-20.0, 20.0]}
    cabinet:
      width: 0.30
      height: 0.30
      depth: 0.35
      wall: 0.015
      mass: 10.0
      door:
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
