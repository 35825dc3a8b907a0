# Drawer: a cabinet with a drawer and no door, to learn pulling on. Placement and the vertical grip as
# in the kitchen (see its comments).
name: drawer
description: A cabinet with one drawer (drawer1).
objects:
  - name: cabinet1
    pose: {x: [0.60, 0.70], y: [-0.20, -0.10], z: [0.30, 0.35], yaw_deg: [-10.0, 10.0]}
    cabinet:
      width: 0.30
      height: 0.30
      depth: 0.35
      drawer:
        name: drawer1
        grip: vertical
        width: [0.18, 0.24]
        height: [0.12, 0.16]
        depth: 0.28
        travel: 0.25
        elevation: [0.12, 0.13]
        mass: [0.8, 1.5]
        handle: {shape: bar, thickness: 0.02, length: [0.08, 0.12], standoff: 0.03}
