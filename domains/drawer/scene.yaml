# Drawer: a cabinet with a drawer and no door, to learn pulling on. Placement as in the kitchen.
name: drawer
description: A cabinet with one drawer (drawer1).
objects:
  - name: cabinet1
    pose: {x: [0.62, 0.72], y: [-0.20, -0.10], z: [0.08, 0.12], yaw_deg: [-10.0, 10.0]}
    cabinet:
      width: 0.30
      height: 0.30
      depth: 0.35
      drawer:
        name: drawer1
        width: [0.18, 0.24]
        height: [0.12, 0.16]
        depth: 0.28
        travel: 0.25
        elevation: [0.08, 0.12]
        mass: [0.8, 1.5]
        handle: {shape: bar, thickness: 0.02, length: [0.08, 0.12], standoff: 0.03}
