"""Reward: progress of the object's joint, potential-based shaping, and a success bonus.

r = w_p (g(f′) − g(f)) + [γ Φ(s′) − Φ(s)] + b·1[β],  Φ(s) = −w_d ‖p_TCP − p_handle‖ + w_g·1[grasp held].

g is signed progress towards β's band (:func:`progress`): f itself for an opening skill, −f for a closing
one, minus the distance to the band for one that reaches a band.

Why potential-based (Ng et al. 1999): the shaping term guides an arm that starts at home (e2e) to the
handle and keeps it holding on, without changing which policies are optimal among those that end an
episode alike; the progress term is the task itself, in fractions of the joint's travel so one weight
fits doors (rad) and drawers (m). Φ is not zeroed at a terminal state, so ending with the handle held
is worth ``grasp`` more than ending after letting go: a deliberate bonus for keeping hold.

Why Φ only for starts at home (``grasp_start_shaping`` off): from a grasp the head has done the
reaching and σ keeps the hand closed, so Φ changes only when a pull slips off the handle. Before any
pull has broken a door's catch, that makes every pull a risk and pushing into the door a safe
nothing: an early actor learns not to pull (``docs/learning.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

from cip_tamp.scene.conditions import JointFraction
from cip_tamp.schema import require


@dataclass(frozen=True)
class RewardConfig:
    gamma: float = 0.99  # must be the learner's discount for the shaping to be policy-invariant
    progress: float = 10.0  # per unit fraction of travel
    reach: float = 1.0  # per metre TCP-to-handle
    grasp: float = 0.5  # potential of holding the handle
    success_bonus: float = 10.0
    grasp_start_shaping: bool = False  # Φ also from a grasp start (every result before the switch had it)

    def __post_init__(self) -> None:
        require(0.0 < self.gamma <= 1.0, "gamma", "expected a discount in (0, 1]")
        for name in ("progress", "reach", "grasp", "success_bonus"):
            require(getattr(self, name) >= 0.0, name, "expected a non-negative weight")


def potential(config: RewardConfig, handle_distance: float, held: bool) -> float:
    """Φ(s): near the handle and holding it is good."""
    return -config.reach * handle_distance + config.grasp * float(held)


def progress(success: JointFraction, fraction: float) -> float:
    """g(f): grows as the joint's fraction of travel ``fraction`` nears β's band ``success``."""
    if success.at_most is None:
        return fraction
    if success.at_least is None:
        return -fraction
    return -max(success.at_least - fraction, 0.0, fraction - success.at_most)


def reward(config: RewardConfig, fraction: float, next_fraction: float, phi: float, next_phi: float,
           success: bool) -> float:
    """One step's reward from the progress g (:func:`progress`) and potentials before and after it."""
    shaping = config.gamma * next_phi - phi
    return config.progress * (next_fraction - fraction) + shaping + config.success_bonus * float(success)
