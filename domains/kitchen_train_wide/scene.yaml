# Kitchen, training over hinge sides and wider placement: kitchen_train (either hinge, drawn per seed) with
# the cabinet placed +-10 cm around the kitchen's centre (the kitchen: +-5 cm), yaw +-20 deg (+-10) and
# the door handle 0.22-0.26 m above the door's bottom edge (0.24); sizes stay the kitchen's, since the
# door must cover the carcass. Train with the kitchen's definitions (see domains/kitchen_train).
extends: kitchen
name: kitchen_train_wide
description: The kitchen cabinet with either hinge side, placed +-10 cm and +-20 deg, for training.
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
        hinge: [left, right]
        width: 0.33
        height: 0.33
        thickness: 0.02
        mass: 2.0
        range_deg: [0.0, 105.0]
        handle: {shape: box, thickness: 0.02, length: 0.10, standoff: 0.04, mass: 0.1}
        handle_height: [0.22, 0.26]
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
