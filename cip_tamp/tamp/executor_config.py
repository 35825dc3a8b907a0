"""How hard the executor tries before it gives up, as one frozen config (the CLI builds it from flags)."""

from __future__ import annotations

from dataclasses import dataclass

from cip_tamp.action_config import GRASP_CLOSE_STEPS
from cip_tamp.schema import require


@dataclass(frozen=True)
class ExecutorConfig:
    """How hard the executor tries before it gives up, and the controller settings it runs π with."""

    max_grasps: int = 5  # grasps tried (the hand sent to them) per step before replanning
    max_candidates: int = 20  # grasps planned for per step: those without a head plan cost no motion
    max_replans: int = 1
    close_steps: int = GRASP_CLOSE_STEPS  # control steps holding still while Γ closes on the handle
    policy_timeout_steps: int = 300  # B's time-out for π (15 s at 20 Hz)
    # Past β, π goes on until the part is this much further into β (fraction of travel), for at most
    # follow_through_steps: releasing and backing off moved kitchen parts back by up to 0.08.
    release_margin: float = 0.06
    follow_through_steps: int = 15
    # ... and stops early once π takes the part back by this much from the furthest it got past β (π acts
    # there out of its training; the shipped open_door turned door2 back below β: kitchen_two_right seed 8)
    turn_back_slack: float = 0.01
    motion_profile: str = "default"

    def __post_init__(self) -> None:
        require(self.max_grasps >= 1, "max_grasps", "expected at least 1")
        require(self.max_candidates >= 1, "max_candidates", "expected at least 1")
        require(self.max_replans >= 0, "max_replans", "expected 0 or more")
        require(self.close_steps >= 1, "close_steps", "expected at least 1")
        require(self.release_margin >= 0.0, "release_margin", "expected a non-negative fraction of travel")
        require(self.follow_through_steps >= 0, "follow_through_steps", "expected 0 or more")
        require(self.turn_back_slack >= 0.0, "turn_back_slack", "expected a non-negative fraction of travel")
