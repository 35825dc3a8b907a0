# Kitchen, open start: the kitchen's cabinet (domains/kitchen/scene.yaml, the same poses and sizes per
# seed) with door1 and drawer1 starting open. The goal of this family is closing: (closed door1) needs the
# drawer shut first, since the open drawer sticks out of the carcass in the door's way.
#
# Why `extends` and not a copy: only the initial state differs; the kitchen's objects stay one file.
# domain.pddl and predicates.yaml are links to the kitchen's for the same reason.
# Why both from 0.85: the drawer can only be open where the door is out of its way. Measured (see
# domains/kitchen/predicates.yaml): the drawer passes its full 0.25 m travel with the door from 70 deg
# on, i.e. 0.67 of the door's 105 deg; 0.85 (89 deg) leaves a margin. The door's catch acts only within
# 3 deg of closed, so an open door stays where it is put (tests/test_initial_state.py measures it).
extends: kitchen
name: kitchen_open
description: The kitchen cabinet with door1 and drawer1 starting open; close the drawer, then the door.
initial:
  door1: [0.85, 1.0]
  drawer1: [0.85, 1.0]
