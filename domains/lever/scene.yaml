# Lever: an arm on a horizontal hinge that tips towards the robot by up to 60 deg. The grip sits at
# 0.40-0.47 m height, 0.55-0.65 m out, where the Panda's horizontal grasps are well conditioned; it is
# vertical so the approach can turn about it (see the kitchen's notes on reach).
name: lever
description: A lever (lever1) on a revolute joint; pull it towards the robot.
objects:
  - name: base1
    pose: {x: [0.60, 0.70], y: [-0.05, 0.05], z: 0.10, yaw_deg: [-10.0, 10.0]}
    lever:
      name: lever1
      grip: vertical
      base_height: 0.15
      arm_length: [0.18, 0.22]
      range_deg: [0.0, 60.0]
      handle: {shape: box, thickness: 0.02, length: 0.08, standoff: 0.03}
      damping: 0.2
      friction: [0.1, 0.3]
