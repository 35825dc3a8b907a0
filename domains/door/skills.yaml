# Learnable skills of this domain (format: docs/skills.md). `cip-tamp train --domain DOMAIN --skill NAME`
# trains one; the skill file it writes takes its PDDL and its success test beta from here.
# Handles are met from 0.3 rad above as well as level: for the Panda's wrist a hand pointing forward and
# down is far from its joint limits where a level one is near them (the expert opens the paper door from
# the best pitched grasp in 10 of 10 scenes).
open_door:
  task: door  # --task door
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
