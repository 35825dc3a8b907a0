# Slide: a knob on a 20 cm prismatic track running across the robot's view (+y). The track top is
# 0.15-0.2 m above the table so a top-down grasp of the knob (0.05 m above the carriage) is well inside
# the Panda's reach at 0.5-0.6 m.
name: slide
description: A knob (slide1) on a prismatic track; slide it to the left.
objects:
  - name: track1
    pose: {x: [0.45, 0.55], y: [-0.05, 0.05], z: 0.0, yaw_deg: [-10.0, 10.0]}
    slide:
      name: slide1
      track_length: 0.40
      track_width: 0.08
      track_height: [0.15, 0.20]
      travel: 0.20
      handle: {shape: bar, thickness: 0.02, length: 0.06, standoff: 0.03}
      damping: 2.0
      friction: [0.5, 1.5]
