# How cip-tamp drives the Panda: the 13-D action's scales, the OSC, the safety envelope σ, Γ and
# joint-space tracking (schema: cip_tamp/control/loop.py ControlConfig; docs/control.md).
# Torque limits are the RobotSpec's (../panda.yaml); these are the paper's defaults.
action: {max_translation: 0.025, max_rotation: 0.25, max_stiffness: 300.0, min_stiffness: 10.0}
osc: {damping_ratio: 1.0, nullspace_damping: 10.0}
safety:
  enabled: true
  max_stiffness: [300.0, 300.0]
  torque_rate_limit: 1000.0   # Nm/s, Franka's datasheet
  sigma1: 0.3
  sigma2: 0.2
  nullspace_stiffness: 100.0
  restoring_stiffness: 400.0
  yield_speed: 0.2          # rad/s: past σ2, a joint still closing in this fast leaves the task no torque
  hold_grasp: true          # while the hand holds the handle, π's release is read as close (docs/control.md)
gripper: {contact_force: 0.5}
joint_impedance: {stiffness: 400.0, damping_ratio: 1.0}
