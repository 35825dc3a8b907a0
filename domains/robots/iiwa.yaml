# KUKA LBR iiwa 7 (pybullet_data's URDF), arm only: proves a second robot is data, not code.
name: iiwa
urdf: pybullet_data://kuka_iiwa/model.urdf
arm_joints: [lbr_iiwa_joint_1, lbr_iiwa_joint_2, lbr_iiwa_joint_3, lbr_iiwa_joint_4, lbr_iiwa_joint_5, lbr_iiwa_joint_6, lbr_iiwa_joint_7]
tcp_frame: lbr_iiwa_link_7
limits:
  lower: [-2.967, -2.094, -2.967, -2.094, -2.967, -2.094, -3.054]
  upper: [2.967, 2.094, 2.967, 2.094, 2.967, 2.094, 3.054]
  velocity: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  torque: [176.0, 176.0, 110.0, 110.0, 110.0, 40.0, 40.0]
home: [0.0, 0.5, 0.0, -1.2, 0.0, 1.0, 0.0]
