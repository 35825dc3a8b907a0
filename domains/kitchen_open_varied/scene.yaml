# Kitchen, open start over the variation: kitchen_train_wide's cabinet (either hinge side drawn per seed,
# placed +-10 cm and +-20 deg, door handle 0.22-0.26 m up) with door1 and drawer1 starting open as in
# kitchen_open; the goal is closing, (closed door1): the drawer first, then the door: closing where the
# kitchen's closing skills never trained (left hinges, wider placement; docs/skills.md, "Measured").
#
# Why the drawer from 0.85: as kitchen_open (the drawer passes its full travel with the door from 0.67 on).
# Why the door 0.8-0.9 (84-95 deg) and not kitchen_open's 0.85-1.0: in kitchen_open the doors at 99-104 deg
# (seeds 9, 14, 46) have a head to no grasp across the bar but one from below (tilts -1.5..1.5 x pitches
# -3..3 rad, both rolls: grasp IK, the joint-limit margin or the hand in the door; seed 46 to none);
# turned up to 20 deg further here, more would be out of reach and the family would measure reach instead
# of the skills. 0.8 is
# the `open` band's lower edge.
# Not in `bench composition`: mostly with a left hinge and the cabinet nearer or turned, 7 of the first
# 20 scenes (the hand's-axes close_drawer; 8 with the part-frame one) have no head to the open drawer's
# handle for any of its grasps (IK inside the joint-limit margin), and such a scene costs 2-5 minutes.
extends: kitchen_train_wide
name: kitchen_open_varied
description: The kitchen cabinet, either hinge, placed +-10 cm and +-20 deg, door and drawer starting open.
initial:
  door1: [0.8, 0.9]
  drawer1: [0.85, 1.0]
