# How each predicate of domain.pddl is grounded from the world (fractions of joint travel, 0 = closed).
# 'open' is also the skill's success test β (named in skills.yaml, docs/skills.md).
open: {joint: {at_least: 0.8}}
closed: {joint: {at_most: 0.05}}
