# How each predicate of domain.pddl is grounded from the world (the initial state is computed, never typed).
# joint: fraction of the object's joint travel, 0 = closed end, 1 = open end (see cip_tamp/cip/conditions.py).
# static: a relation the scene lists, e.g. (blocks door1 drawer1).
# Between the two bands an object is neither open nor closed (ajar); skills then still apply.
# 'open' is also every skill's success test β (named in skills.yaml, docs/skills.md), so β implies the PDDL
# effect. Door: 0.8 of its 105 deg is 84 deg. Measured (docs/control.md): with the door held at an
# angle and a 30 N pull on the drawer handle, the drawer opened 0.166 m at 64 deg, 0.208 m at 68 deg
# and its full 0.25 m from 70 deg on (seeds 0-3 alike); an unheld door below ~75 deg is shoved to its
# stop by the drawer. 84 deg leaves 14 deg over the 70 deg that frees the drawer, for a door that
# springs back a little when released; the paper's 0.3 rad would leave the drawer blocked.
# Drawer: 0.8 of 0.25 m is 0.20 m.
open: {joint: {at_least: 0.8}}
closed: {joint: {at_most: 0.05}}
blocks: {static: true}
