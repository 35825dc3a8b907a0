"""UCB1 over a fixed set of grasp candidates: which grasp to try next while a skill is learned.

score(i) = successes(i) / n(i) + c·√(ln t / n(i)), t the total tries; an untried grasp scores +∞,
so each is tried once before any is repeated. Why UCB: a grasp that worked once is not trusted
forever, and one that failed early is retried once its bonus outgrows the others' lead.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cip_tamp.errors import CipTampError


class UCB:
    """Counts per arm; ``c`` (default 1) weighs exploration."""

    def __init__(self, arms: int, c: float = 1.0, successes: Sequence[int] | None = None,
                 tries: Sequence[int] | None = None) -> None:
        if arms < 1 or c < 0:
            raise CipTampError(f"UCB needs at least one arm and c >= 0, got {arms} arms and c = {c}")
        self.c = float(c)
        self.successes = np.zeros(arms, dtype=int) if successes is None else np.array(successes, dtype=int)
        self.tries = np.zeros(arms, dtype=int) if tries is None else np.array(tries, dtype=int)
        if self.successes.shape != (arms,) or self.tries.shape != (arms,) or np.any(self.successes > self.tries):
            raise CipTampError(f"UCB counts must be {arms} per arm with successes <= tries")

    @property
    def arms(self) -> int:
        return len(self.tries)

    def scores(self) -> np.ndarray:
        t = max(int(self.tries.sum()), 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = self.successes / self.tries + self.c * np.sqrt(np.log(t) / self.tries)
        return np.where(self.tries == 0, np.inf, s)

    def select(self, available: Sequence[int] | None = None) -> int:
        """The arm with the highest score among ``available`` (default all); ties go to the first."""
        arms = np.arange(self.arms) if available is None else np.asarray(available, dtype=int)
        if len(arms) == 0:
            raise CipTampError("UCB has no arm to choose from (no reachable grasp)")
        return int(arms[np.argmax(self.scores()[arms])])

    def update(self, arm: int, success: bool) -> None:
        self.tries[arm] += 1
        self.successes[arm] += int(success)

    def best(self) -> int:
        """The arm with the highest success rate so far (untried arms count as 0)."""
        rate = np.divide(self.successes, self.tries, out=np.zeros(self.arms), where=self.tries > 0)
        return int(np.argmax(rate))
