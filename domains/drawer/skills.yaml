# Learnable skills of this domain (format: docs/skills.md). `cip-tamp train --domain DOMAIN --skill NAME`
# trains one; the skill file it writes takes its PDDL and its success test beta from here.
# Pitched grasps as for the door (the expert opens the raised drawer from the best one in 8 of 8 scenes).
open_drawer:
  task: drawer  # --task drawer
  object_type: drawer
  part: drawer1
  direction: open
  success: open
  precondition: ["(not (open ?o))"]
  add: ["(open ?o)"]
  delete: ["(closed ?o)"]
  horizon: 100
  grasp_pitches: [0.0, 0.3]
  demos: 10
