# Success β per task (schema: cip_tamp/control/termination.py DomainSuccess): the part's joint at
# least 'threshold' (rad or m) from closed.
#
# door1: 1.466 rad (84 deg). Measured (docs/control.md): with the door held at an angle and a 30 N
# pull on the drawer handle, the drawer opened 0.166 m at 64 deg, 0.208 m at 68 deg and its full
# 0.25 m from 70 deg on (seeds 0-3 alike); an unheld door below ~75 deg is shoved to its stop by the
# drawer. 84 deg is the 'open' predicate's 0.8 of the 105 deg range (predicates.yaml), so β implies
# (open door1), and it leaves 14 deg over the 70 deg that frees the drawer for a door that springs
# back a little when released. The paper's 0.3 rad would leave the drawer blocked.
# drawer1: 0.20 m, the 'open' predicate's 0.8 of 0.25 m travel.
tasks:
  - {part: door1, threshold: 1.466}
  - {part: drawer1, threshold: 0.20}
