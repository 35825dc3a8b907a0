# Task-planner profile (cip_tamp/tamp/planner.py). Engines are tried in order: the next one runs only
# if the previous is not installed, errors or times out (a proven-unsolvable answer is final).
# pyperplan is STRIPS-only: the problem is compiled down for it (quantifiers, disjunctions and
# negative conditions removed) and it ignores timeout_s.
engines: [fast-downward, pyperplan]
timeout_s: 30.0
