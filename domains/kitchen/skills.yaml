# Learnable skills of this domain (format: docs/skills.md). `cip-tamp train --domain DOMAIN --skill NAME`
# trains one; the skill file it writes takes its PDDL and its success test beta from here.
# Door and drawer handles are met from 0.3 rad above as well as level (see domains/door/skills.yaml).
# setup: parts put inside a predicate's band (its middle) at every reset, e.g. the door open so the
# drawer behind it can move; a [low, high] range of fractions is drawn anew at every reset.
open_door:
  task: open_door
  object_type: door
  part: door1
  direction: open
  success: open
  precondition: ["(not (open ?o))"]
  add: ["(open ?o)"]
  delete: ["(closed ?o)"]
  horizon: 100
  grasp_pitches: [0.0, 0.3]
  demos: 10
open_drawer:
  task: open_drawer
  object_type: drawer
  part: drawer1
  direction: open
  success: open
  precondition: ["(not (open ?o))", "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"]
  add: ["(open ?o)"]
  delete: ["(closed ?o)"]
  horizon: 100
  grasp_pitches: [0.0, 0.3]
  demos: 10
  setup: {door1: open}
close_drawer:
  task: close_drawer
  object_type: drawer
  part: drawer1
  direction: close
  success: closed
  # ?d: the door an open drawer obstructs (predicates.yaml's sweep); closing the drawer frees it.
  parameters: {o: drawer, d: door}
  precondition: ["(not (closed ?o))", "(forall (?b - door) (imply (blocks ?b ?o) (open ?b)))"]
  add: ["(closed ?o)"]
  delete: ["(open ?o)", "(obstructs ?o ?d)"]
  horizon: 100
  grasp_pitches: [0.0, 0.3]
  demos: 10
  setup: {door1: open, drawer1: open}
close_door:
  task: close_door
  object_type: door
  part: door1
  direction: close
  success: closed
  precondition: ["(not (closed ?o))", "(forall (?x - drawer) (not (obstructs ?x ?o)))"]
  add: ["(closed ?o)"]
  delete: ["(open ?o)"]
  horizon: 100
  # 1.57: from straight above, along the bar. Wide open (95-105 deg, the cabinet turned up to 10 deg
  # more) the handle's face looks away from the arm: of 20 kitchen scenes at 105 deg, 11 have a training
  # start among pitches 0 and 0.3, 18 with 1.57 added (1.5: 17; at 100 deg 15 and 18; -0.3 adds none).
  # -0.9: from below, 52 deg up. kitchen_open seeds 9 and 14 (door at 99-100 deg, the cabinet far right)
  # have no head to any other grasp across the bar (tilts -1.5..1.5 x pitches -3..3: grasp IK, the joint-
  # limit margin, the hand in the door, or a pre-grasp out of reach from above); this one has (-0.8 too,
  # in seed 14 only). Appended last: a skill's candidate list is its initiation data's index.
  grasp_pitches: [0.0, 0.3, 1.57, -0.9]
  demos: 10
  # over the whole `open` band it meets (open_door leaves it there; kitchen_open starts at 0.85-1.0)
  setup: {door1: [0.8, 1.0]}
