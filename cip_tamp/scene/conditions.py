"""Tests on an articulated object's joint, shared by predicates (grounding) and skills (success β).

Why one type: "the drawer is open" for the planner and "open_drawer succeeded" for the executor are
the same kind of check -- the joint is past some fraction of its travel from closed (0) to open (1) --
so they are written, validated and evaluated the same way. In ``scene`` because a fraction of travel
is a property of a scene's articulation, and the planning domain (below ``cip``) grounds predicates by it.
"""

from __future__ import annotations

from dataclasses import dataclass

from cip_tamp.schema import require


@dataclass(frozen=True)
class JointFraction:
    """Holds when the joint's fraction of travel is ``>= at_least`` and/or ``<= at_most``."""

    at_least: float | None = None
    at_most: float | None = None

    def __post_init__(self) -> None:
        require(self.at_least is not None or self.at_most is not None, "at_least",
                "give at_least and/or at_most (fractions of travel, 0 = closed, 1 = open)")
        for name in ("at_least", "at_most"):
            v = getattr(self, name)
            require(v is None or 0.0 <= v <= 1.0, name, f"expected a fraction in [0, 1], got {v}")
        if self.at_least is not None and self.at_most is not None:
            require(self.at_least <= self.at_most, "at_most", "must not be below at_least (empty band)")

    def __call__(self, fraction: float) -> bool:
        low = self.at_least is None or fraction >= self.at_least
        return low and (self.at_most is None or fraction <= self.at_most)

    def depth(self, fraction: float) -> float:
        """How far ``fraction`` lies inside the band: the distance to its nearest bound, negative outside.
        Why: "further into β" must mean the same for an opening, a closing and a band skill."""
        low = float("inf") if self.at_least is None else fraction - self.at_least
        return min(low, float("inf") if self.at_most is None else self.at_most - fraction)

    def tightened(self, margin: float) -> JointFraction:
        """The band moved inwards by ``margin`` at each bound it has (kept within [0, 1]); a band too narrow
        for that becomes its middle. Why: a part stopped right at a bound falls back out when released."""
        low = None if self.at_least is None else min(1.0, self.at_least + margin)
        high = None if self.at_most is None else max(0.0, self.at_most - margin)
        if low is not None and high is not None and low > high:
            low = high = 0.5 * (self.at_least + self.at_most)
        return JointFraction(low, high)

    def __str__(self) -> str:
        parts = ([f">= {self.at_least:g}"] if self.at_least is not None else []) + (
            [f"<= {self.at_most:g}"] if self.at_most is not None else [])
        return "joint fraction " + " and ".join(parts)


def travel_fraction(position: float, closed: float, open_: float) -> float:
    """Fraction of travel of ``position`` from ``closed`` (0) to ``open_`` (1); either direction works."""
    if open_ == closed:
        raise ValueError(f"joint range is empty (closed = open = {closed})")
    return (position - closed) / (open_ - closed)
