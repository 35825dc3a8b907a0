# Franka Emika Panda (pybullet_data's URDF). Limits are Franka's datasheet values, which lie inside
# the URDF's looser ones; torque limits 87 Nm (joints 1-4) and 12 Nm (5-7).
name: panda
urdf: pybullet_data://franka_panda/panda.urdf
arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
tcp_frame: panda_grasptarget
limits:
  lower: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
  upper: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
  velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
  torque: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
gripper:
  finger_joints: [panda_finger_joint1, panda_finger_joint2]
  pad_links: [panda_leftfinger, panda_rightfinger]
  max_width: 0.08
  # Franka Hand's continuous grasp force (70 N; 140 N peak). At 40 N the two pads (friction 0.5) held
  # ~40 N, barely over the ~35 N that breaks the doors' catch, and learned door policies slipped off.
  force: 70.0
# link7 and the hand overlap in every pose of this URDF; the two fingers touch each other when closed.
disabled_collision_links: [[panda_link7, panda_hand], [panda_leftfinger, panda_rightfinger]]
