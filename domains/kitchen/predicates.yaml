# How each predicate of domain.pddl is grounded from the world (the initial state is computed, never typed).
# joint: fraction of the object's joint travel, 0 = closed end, 1 = open end (see cip_tamp/cip/conditions.py).
# static: a relation the scene lists, e.g. (blocks door1 drawer1).
# sweep: a relation of two parts read off the state and the scene's shapes (docs/predicates.md).
# Between the closed and open bands an object is neither (the middle of that is ajar); skills then still apply.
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
# A band: neither open nor closed, e.g. a door left part-way open.
ajar: {joint: {at_least: 0.2, at_most: 0.6}}
# A relation read off the state (docs/predicates.md): the door, closed from open, is stopped by the drawer
# where it is now before it reaches 'closed' -- computed from the scene's shapes, so it holds for cabinets
# of any size. Kitchen: the drawer fully out (0.25 m) holds the door at ~76 deg; it obstructs once it is
# out ~2.2 cm (the door stopped beyond 0.05 of its travel, 5 deg).
obstructs: {sweep: {moving: d, short_of: closed}}
