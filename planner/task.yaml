# Task-planner profile (cip_tamp/tamp/planner.py). Engines are tried in order: the next one runs only
# if the previous is not installed, errors or times out (a proven-unsolvable answer is final).
# pyperplan is STRIPS-only: the problem is compiled down for it (quantifiers, disjunctions and
# negative conditions removed) and it ignores timeout_s. Fast Downward runs as a program (the driver in
# up_fast_downward) on PDDL written to a temporary folder; fast-downward is lama-first, fast-downward-opt
# is A* with LM-cut, which has no axioms: a condition that needs them (a forall, like open_drawer's
# precondition) gives UNSUPPORTED_PROBLEM.
engines: [fast-downward, pyperplan]
timeout_s: 30.0
