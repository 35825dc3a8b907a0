"""The CIP interface: what the skill library, the planner and the executor ask of a skill.

A Composable Interaction Primitive is a tuple of components. This Protocol names the ones that are
the skill's own -- everything else (head and tail motion plans, the grasp controller Γ, the failure
monitor B with its time-outs) is shared machinery in ``control``/``motion``/``tamp`` and needs no per-skill
code. Anything with these attributes is a CIP: a skill loaded from disk, or a user-written one whose π is
scripted (a push), registered through ``SkillLibrary.register``.

- ``spec``: the symbolic description (:class:`~cip_tamp.cip.spec.SkillSpec`): name, object type,
  PDDL action (what the planner uses), success test, observation and action spaces.
- ``policy`` (π): observation vector → action vector, both in ``spec``'s order. ``None`` means the
  skill's weights are on disk but no network has been bound to them yet (the learning layer builds the
  network from ``spec.components["policy"]`` and the state dict); such a skill can be planned with but
  not executed.
- ``initiation`` (I): the probability that the skill succeeds from each candidate grasp; ``None``
  means every reachable grasp is admissible.
- ``success`` (β): called with the target object's fraction of joint travel (0 closed, 1 open).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from cip_tamp.cip.spec import SkillSpec


class Policy(Protocol):
    """π: one observation (``spec.observation`` order) → one action (``spec.action`` order).

    A policy may also define ``start(world, part)``: the executor calls it before each execution, so a
    stateful or scripted policy (e.g. :class:`~cip_tamp.cip.scripted.HandleFollower`) knows where it acts.
    """

    def __call__(self, observation: np.ndarray) -> np.ndarray: ...


class InitiationSet(Protocol):
    """I: for grasp candidates (one feature row each), the probability that the skill succeeds."""

    def probabilities(self, grasps: np.ndarray) -> np.ndarray: ...


class SuccessCondition(Protocol):
    """β: has the skill achieved its effect, given the object's fraction of joint travel?"""

    def __call__(self, fraction: float) -> bool: ...


@runtime_checkable
class CIP(Protocol):
    """A skill the library can hold, the planner can order and the executor can run."""

    spec: SkillSpec
    policy: Policy | None
    initiation: InitiationSet | None
    success: SuccessCondition
