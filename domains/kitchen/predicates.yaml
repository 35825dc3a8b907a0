# How each predicate of domain.pddl is grounded from the world (the initial state is computed, never typed).
# joint: fraction of the object's joint travel, 0 = closed end, 1 = open end (see cip_tamp/cip/conditions.py).
# static: a relation the scene lists, e.g. (blocks door1 drawer1).
# Between the two bands an object is neither open nor closed (ajar); skills then still apply.
open: {joint: {at_least: 0.8}}
closed: {joint: {at_most: 0.05}}
blocks: {static: true}
