"""The order a plan's steps run in: the task planner's, except that a step the parts opened before it
would block is moved before them, where the plan's own preconditions allow.

Why: the task planner orders independent steps arbitrarily (door3, door2, door1 along a row of three
cabinets) and knows nothing of geometry. An opened door stands out in front of its neighbour's handle:
in kitchen_three scene 8, door1 opened after door2 had every grasp's approach blocked or π stuck, twice.
Whether a step is blocked is asked of the caller (:class:`~cip_tamp.tamp.executor.Executor`: the
planning scene posed as the earlier steps leave the parts); the order here keeps every step's
preconditions true when it runs (add and delete effects applied in turn) and the goal true at the end,
or the planner's order is kept.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from cip_tamp.cip.spec import PddlAction
from cip_tamp.pddl import Formula, instantiate
from cip_tamp.tamp.grounding import GroundedState, holds
from cip_tamp.tamp.planner import PlanStep

Blocked = Callable[[PlanStep, Sequence[PlanStep]], bool]  # (step, the steps before it) -> is it blocked


def _applied(state: GroundedState, action: PddlAction, step: PlanStep) -> GroundedState:
    deleted = {instantiate(a, step.binding) for a in action.delete_atoms}
    added = {instantiate(a, step.binding) for a in action.add_atoms}
    return replace(state, facts=frozenset((state.facts - deleted) | added))


def _next(ready: list[PlanStep], done: list[PlanStep], blocked: Blocked) -> PlanStep:
    """The first of the ``ready`` steps that blocks none of the others not blocked now; else the first.
    A step blocked now stays eligible: deferring it cannot unblock it (later steps only open more), and
    deferring one measured blocked while a grasp still worked sent the arm on a long transit past an
    opened door at the end (kitchen_three scene 7)."""
    unblocked = [s for s in ready if not blocked(s, done)]
    for step in ready:
        if not any(blocked(other, [*done, step]) for other in unblocked if other is not step):
            return step
    return ready[0]


def ordered(steps: Sequence[PlanStep], state: GroundedState, goal: Formula,
            action: Callable[[PlanStep], PddlAction], blocked: Blocked) -> list[PlanStep]:
    """``steps`` reordered greedily: next, of the remaining steps whose preconditions hold (in the
    planner's order), the first that does not block another one not blocked now (:func:`_next`). The
    planner's order if the result would not be valid."""
    remaining, done, now = list(steps), [], state
    while remaining:
        ready = [s for s in remaining if all(holds(f, now, s.binding) for f in action(s).preconditions)]
        if not ready:
            return list(steps)
        step = ready[0] if len(ready) == 1 else _next(ready, done, blocked)
        remaining.remove(step)
        done.append(step)
        now = _applied(now, action(step), step)
    return done if holds(goal, now) else list(steps)
