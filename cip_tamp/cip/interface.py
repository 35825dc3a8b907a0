"""The CIP interface: what the skill library, the planner and the executor ask of a skill -- and only that.

A Composable Interaction Primitive is a tuple of components. This Protocol names the ones that are
the skill's own -- everything else (head and tail motion plans, the grasp controller Γ, the failure
monitor B with its time-outs) is shared machinery in ``control``/``motion``/``tamp`` and needs no per-skill
code. Anything with these attributes is a CIP: a skill loaded from disk, or a user-written one whose π is
scripted (a push), registered through ``SkillLibrary.register``.

- ``spec``: the symbolic description (:class:`~cip_tamp.cip.spec.SkillSpec`). The planner reads its
  ``name`` and PDDL action; the executor reads ``success.object`` (the part π acts on),
  ``success.joint`` (β: the band of the part's fraction of joint travel, 0 closed to 1 open, in which
  π has succeeded) and ``action.config`` (how π's action vectors are read: scales, stiffness floor, frame).
- ``policy`` (π): observation vector → action vector, both in ``spec``'s order. ``None`` means the
  skill's weights are on disk but no network has been bound to them yet
  (:func:`~cip_tamp.cip.runnable.runnable` builds it from ``spec.components["policy"]`` and the state
  dict); such a skill can be planned with but not executed.
- ``initiation`` (I): the skill's own grasp candidates in the part's handle frame, ranked by how often π
  succeeded from each; ``None`` means the part is perceived and every reachable grasp is admissible,
  best by reachability first.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from cip_tamp.cip.spec import SkillSpec

if TYPE_CHECKING:  # grasps need pinocchio and perception; planning reads skills without them
    from cip_tamp.cip.grasps import ObjectGrasp


class Policy(Protocol):
    """π: one observation (``spec.observation`` order) → one action (``spec.action`` order).

    A policy may also define ``start(world, part)``: the executor calls it before each execution, so a
    stateful or scripted policy (e.g. :class:`~cip_tamp.cip.scripted.HandleFollower`) knows where it acts.
    """

    def __call__(self, observation: np.ndarray) -> np.ndarray: ...


class InitiationSet(Protocol):
    """I: grasps ``X_OG`` in the part's handle frame, and how well π did from each (the executor tries
    the reachable ones best first and reports each one's rate)."""

    @property
    def grasps(self) -> Sequence[ObjectGrasp]: ...

    def success_rates(self) -> np.ndarray:
        """One rate of success per grasp, in ``grasps`` order."""
        ...

    def ranked_by_success(self, available: Sequence[int]) -> list[int]:
        """``available`` (indices into ``grasps``), best first."""
        ...


@runtime_checkable
class CIP(Protocol):
    """A skill the library can hold, the planner can order and the executor can run."""

    spec: SkillSpec
    policy: Policy | None
    initiation: InitiationSet | None
