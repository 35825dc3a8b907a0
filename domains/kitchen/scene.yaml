# Kitchen: a cabinet whose hinged door blocks the drawer inside it. Open door1, then drawer1.
#
# Object frame (see cip_tamp/scene/cabinet.py): origin at the bottom centre of the carcass front,
# x into the cabinet, z up; the robot base is the world origin, looking along +x.
#
# Choices, and why:
# - Reach: the carcass front sits 0.60-0.70 m in front of the robot (the door's outer face 2 cm
#   nearer), its base 0.30-0.35 m high so both handles are at 0.54-0.60 m, about 0.25 m above the
#   shoulder (0.33 m), where a hand pointing forward and a little down keeps the wrist off its limits.
#   Found here: with the base at 0.15-0.20 m (handles at 0.39-0.45 m) the motion planner found a head
#   to a drawer grasp (the door open) in 6 of 15 scenes, at 0.30-0.35 m in 13 of 15; a horizontal
#   grasp aimed straight along the line from the robot base needs panda_joint6 ~ q2 - q4 + pi/2, past
#   its 3.75 rad limit at these distances, so grasps come in obliquely (turned about the grip axis)
#   or from above; tests/test_scene.py checks every handle with such grasps.
# - Hinge on the RIGHT (-y), with the cabinet on the robot's right (y = -0.20..-0.10): the door swings
#   out to the right edge of the workspace (open, it lies along x at y ~ -0.3), away from the arm and
#   from the robot's mid-line, instead of into the space in front of the base that the forearm sweeps
#   (with a left hinge the open door stood right in front of the robot, where the arm works).
# - The door handle is a square box (it cannot spin in the grip the way a round bar did), high on the
#   door (0.24 m of 0.33) so the forearm, which comes down to the hand from above, clears the door top.
# - Drawer 0.20 m wide in a 0.30 m carcass (5 cm side clearance, the notes' probe used 3 cm): the
#   door (held still) lets a 0.15 m pull through at ~62 deg and 0.20 m at ~72 deg instead of ~80-90 deg.
#   Its bar handle stops 7 mm behind the closed door, so the door physically blocks it.
# - The drawer's bar is VERTICAL, like the door's, so both are grasped the same way and the approach can
#   turn freely about the bar (see Reach); a horizontal bar leaves only an approach pitched up or down.
# - Catch: 10 Nm within 3 deg of closed. A 40 N drawer pull acts on the door ~0.165 m from the hinge
#   (6.6 Nm), so the catch holds; pulling the door handle (~0.29 m from the hinge) breaks it at ~35 N.
name: kitchen
description: Cabinet with a hinged door (door1) in front of a drawer (drawer1); the door must open first.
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
