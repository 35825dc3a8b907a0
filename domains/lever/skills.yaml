# Learnable skills of this domain (format: docs/skills.md). `cip-tamp train --domain DOMAIN --skill NAME`
# trains one; the skill file it writes takes its PDDL and its success test beta from here.
pull_lever:
  task: lever  # --task lever
  object_type: lever
  part: lever1
  direction: open
  success: open
  precondition: ["(not (open ?o))"]
  add: ["(open ?o)"]
  delete: ["(closed ?o)"]
  horizon: 100
  demos: 10
