# Success β per task (schema: cip_tamp/control/termination.py DomainSuccess): the part's joint at
# least 'threshold' (rad or m) from closed. Set to this domain's 'open' predicate (0.8 of the joint's
# travel, predicates.yaml), so a skill's β implies its PDDL effect; the paper used 0.2.
tasks:
  - {part: slide1, threshold: 0.16}
