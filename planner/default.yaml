# Default motion-planning profile (see docs/motion.md). Every key is optional; these are the defaults
# written out so a user sees what can be tuned.
description: RRTConnect, straight line first, fixed-step shortcutting; coal collision checking.
algorithm: RRTConnect        # also RRT, RRTstar, InformedRRTstar, PRM, PRMstar, BITstar
time_limit: 1.0              # s per joint-space query; optimising planners use all of it
range: 0.0                   # extension length (rad); 0 lets OMPL choose (a fifth of the space's extent)
try_direct: true             # check the straight joint-space segment before running OMPL
simplify: true
simplify_steps: 30           # reduceVertices + partialShortcutPath steps (a step count keeps it deterministic)
ik_attempts: 4               # ranked IK solutions tried per target pose (after the one nearest the start)
ik_restarts: 8               # random restarts for them (each failing one costs the IK's full iteration budget)
ik_seeded_iterations: 150    # iteration budget of the IK seeded at the start and at home, tried first
joint_limit_margin: 0.32     # rad kept from the joint limits (control's safety envelope blocks within sigma1 = 0.3)
collision:
  backend: coal              # coal (through pinocchio, batched) or fcl (python-fcl)
  robot_margin: 0.001        # m the robot hulls are grown by (PyBullet collides hulls with a 1 mm margin)
  padding: 0.005             # m obstacles are inflated by (tracking error when executed)
  max_motion_between_checks: 0.005   # m any robot point may move between two checked states
  self_collision: {samples: 10000, always_fraction: 0.95, disable_never: true, seed: 0}
timing:
  velocity_scale: 0.5        # fraction of the joint velocity limits
  acceleration_scale: 0.5    # fraction of the joint acceleration limits
approach:
  pre_grasp_distance: 0.10   # m the pre-grasp is backed off along the approach axis
  short_pre_grasp_distance: 0.05   # m tried when no pre-grasp that far is reachable (a handle facing away); 0: none
  retreat_distance: 0.10     # m the tail retreats along it after opening
  short_retreat_distances: [0.05, 0.03]   # m tried in turn when that retreat is blocked (each must clear the handle)
  cartesian_step: 0.01       # m between IK points of the straight approach/retreat
  max_joint_step: 0.2        # rad: a larger jump between two IK points is a discontinuity
  approach_axis: [0.0, 0.0, 1.0]   # in the gripper (TCP) frame: the hand moves along +z to grasp
