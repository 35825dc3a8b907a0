"""The learned initiation set I of a skill: grasp candidates in the object frame, UCB, a classifier.

While a skill is trained, :meth:`GraspInitiationSet.select` picks the next grasp by UCB among the
reachable ones and :meth:`record` books the episode's β/B verdict (its reason kept); every record
refits the classifier, which gives a probability to any grasp -- also to freshly perceived ones --
so at plan time the executor tries the most probable reachable grasp and falls back down
:meth:`ranked`. Evaluation runs select greedily and record nothing. The state is plain JSON
(:meth:`to_dict`, saved inside the skill folder by ``save_skill``, which writes atomically).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cip_tamp.cip.bandit import UCB
from cip_tamp.cip.classifier import ClassifierConfig, GraspClassifier
from cip_tamp.cip.grasps import FEATURES, ObjectGrasp, feature_matrix
from cip_tamp.control import Verdict
from cip_tamp.errors import CipTampError

FORMAT = 1
PRIOR_TRIES = 2.0  # pseudo-tries pulling each grasp's rate towards the skill's overall success rate


def smoothed_success(successes: np.ndarray, tries: np.ndarray) -> np.ndarray:
    """Each arm's success rate shrunk towards the rate over all arms: (s + m p̄) / (n + m), m = 2.

    Why not Laplace's (s + 1) / (n + 2): it shrinks towards 1/2, so while a skill is still rarely
    successful a grasp tried once and failed (1/3) outranks one that has succeeded once in 14 (1/8),
    and evaluation (and the executor) start from a grasp π has hardly trained from. Shrinking towards
    the skill's own rate p̄ ranks an untried grasp as an average one. Laplace's when nothing was tried."""
    s, n = np.asarray(successes, float), np.asarray(tries, float)
    overall = s.sum() / n.sum() if n.sum() > 0 else 0.5
    return (s + PRIOR_TRIES * overall) / (n + PRIOR_TRIES)


def ranked_by_success(successes: np.ndarray, tries: np.ndarray, available: Sequence[int]) -> list[int]:
    """``available`` arms best first by :func:`smoothed_success`; ties to the most tried, then the
    lowest index.

    Why not the initiation classifier's ranking for evaluation: with tens of outcomes its logistic fit
    over grasp features extrapolates -- it ranked a never-tried grasp first (0.42) over the one that had
    succeeded 9 times -- and its features fold the two wrist rolls together."""
    rate = smoothed_success(successes, tries)
    return sorted(available, key=lambda i: (-rate[i], -tries[i], i))


class InitiationDataError(CipTampError):
    """Initiation-set JSON that does not match the format; names the entry that is wrong."""

    def __init__(self, field: str, problem: str) -> None:
        self.field, self.problem = field, problem
        super().__init__(f"initiation data: '{field}': {problem}")


@dataclass(frozen=True)
class Outcome:
    """One training episode started from grasp ``grasp``: β's success or B's reason and detail."""

    grasp: int
    success: bool
    reason: str
    detail: str = ""


class GraspInitiationSet:
    """Satisfies :class:`~cip_tamp.cip.interface.InitiationSet`; the classifier's ``probabilities`` also
    score grasps it has not tried (``cip-tamp grasps``)."""

    def __init__(self, grasps: Sequence[ObjectGrasp], c: float = 1.0, outcomes: Sequence[Outcome] = (),
                 classifier: ClassifierConfig | None = None) -> None:
        if not grasps:
            raise CipTampError("an initiation set needs at least one grasp candidate")
        self.grasps = list(grasps)
        self.bandit = UCB(len(self.grasps), c)
        self.classifier = GraspClassifier(classifier or ClassifierConfig())
        self.outcomes: list[Outcome] = []
        for o in outcomes:
            self.bandit.update(o.grasp, o.success)
            self.outcomes.append(o)
        self._refit()

    def _refit(self) -> None:
        if self.outcomes:
            X = feature_matrix([self.grasps[o.grasp] for o in self.outcomes])
            self.classifier.fit(X, np.array([o.success for o in self.outcomes], dtype=float))

    def probabilities(self, grasps: np.ndarray) -> np.ndarray:
        """I(g) for feature rows (:data:`~cip_tamp.cip.grasps.FEATURES` order)."""
        return self.classifier.probabilities(grasps)

    def grasp_probabilities(self, indices: Sequence[int] | None = None) -> np.ndarray:
        chosen = self.grasps if indices is None else [self.grasps[i] for i in indices]
        return self.probabilities(feature_matrix(chosen))

    def ranked(self, available: Sequence[int]) -> list[int]:
        """``available`` grasps, most probable first (stable: equal probabilities keep the given order)."""
        p = self.grasp_probabilities(available)
        return [available[i] for i in np.argsort(-p, kind="stable")]

    def success_rates(self) -> np.ndarray:
        """Per grasp, the smoothed rate of β over the recorded outcomes (:func:`smoothed_success`)."""
        return smoothed_success(self.bandit.successes, self.bandit.tries)

    def ranked_by_success(self, available: Sequence[int]) -> list[int]:
        """``available`` grasps, best first by :meth:`success_rates` (:func:`ranked_by_success`)."""
        return ranked_by_success(self.bandit.successes, self.bandit.tries, available)

    def select(self, available: Sequence[int], evaluation: bool = False) -> int:
        """The grasp to start from: UCB while training, the most probable one in evaluation runs."""
        if not available:
            raise CipTampError("no reachable grasp to start the skill from")
        return self.ranked(available)[0] if evaluation else self.bandit.select(available)

    def record(self, grasp: int, verdict: Verdict, evaluation: bool = False) -> None:
        """Book an episode's β/B verdict for ``grasp``; evaluation runs leave I unchanged."""
        if evaluation:
            return
        if not 0 <= grasp < len(self.grasps):
            raise CipTampError(f"grasp {grasp} is not one of the {len(self.grasps)} candidates")
        self.outcomes.append(Outcome(grasp, verdict.success, verdict.reason.value, verdict.detail))
        self.bandit.update(grasp, verdict.success)
        self._refit()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready state (the classifier is refitted on load, so only its inputs are stored)."""
        return {"format": FORMAT, "features": list(FEATURES), "c": self.bandit.c,
                "grasps": [g.to_dict() for g in self.grasps],
                "outcomes": [vars(o) for o in self.outcomes]}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], classifier: ClassifierConfig | None = None) -> GraspInitiationSet:
        """Validate and rebuild; every problem is one :class:`InitiationDataError` naming the entry."""
        if data.get("format") != FORMAT:
            raise InitiationDataError("format", f"expected {FORMAT}, got {data.get('format')!r}")
        if list(data.get("features", [])) != list(FEATURES):
            raise InitiationDataError("features", f"expected {list(FEATURES)}")
        grasps = []
        for i, g in enumerate(data.get("grasps") or []):
            try:
                grasps.append(ObjectGrasp.from_dict(g))
            except (KeyError, TypeError, ValueError) as err:
                raise InitiationDataError(f"grasps[{i}]", str(err) or "malformed") from None
        if not grasps:
            raise InitiationDataError("grasps", "expected at least one grasp")
        outcomes = []
        for i, o in enumerate(data.get("outcomes", [])):
            try:
                outcome = Outcome(int(o["grasp"]), bool(o["success"]), str(o["reason"]), str(o.get("detail", "")))
            except (KeyError, TypeError, ValueError) as err:
                raise InitiationDataError(f"outcomes[{i}]", f"malformed ({err})") from None
            if not 0 <= outcome.grasp < len(grasps):
                raise InitiationDataError(f"outcomes[{i}].grasp", f"{outcome.grasp} is not one of {len(grasps)} grasps")
            outcomes.append(outcome)
        c = data.get("c", 1.0)
        if isinstance(c, bool) or not isinstance(c, (int, float)) or c < 0:
            raise InitiationDataError("c", f"expected a non-negative number, got {c!r}")
        return cls(grasps, float(c), outcomes, classifier)
