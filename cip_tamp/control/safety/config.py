"""σ's configuration (one robot's limits on what the controllers command) and its intervention counts."""

from __future__ import annotations

from dataclasses import dataclass, fields

from cip_tamp.schema import require


@dataclass(frozen=True)
class SafetyConfig:
    """σ for one robot (``domains/robots/control/<robot>.yaml``); torque limits come from the RobotSpec."""

    enabled: bool = True
    max_stiffness: tuple[float, float] = (300.0, 300.0)  # position, rotation (1/s²)
    torque_rate_limit: float = 1000.0  # Nm/s (Franka's datasheet dτ/dt limit)
    sigma1: float = 0.3  # rad from a limit: null-space recovery
    sigma2: float = 0.2  # rad from a limit: direct restoring torque
    nullspace_stiffness: float = 100.0  # 1/s²
    restoring_stiffness: float = 400.0  # 1/s²
    yield_speed: float = 0.2  # rad/s: a latched joint closing in this fast leaves the task no torque
    nullspace_reach: float = 0.05  # (I − J⁺J)_jj below this: the null space cannot move joint j
    hold_grasp: bool = True  # refuse π's release while the handle is held: letting go is Γ's, after β

    def __post_init__(self) -> None:
        require(all(k > 0 for k in self.max_stiffness), "max_stiffness", "expected positive numbers")
        require(self.torque_rate_limit > 0, "torque_rate_limit", "expected a positive number (Nm/s)")
        require(self.sigma2 > 0, "sigma2", "expected a positive distance in rad")
        require(self.sigma1 > self.sigma2, "sigma1", f"expected sigma1 > sigma2 ({self.sigma2})")
        require(0 < self.nullspace_reach < 1, "nullspace_reach", "expected a number in (0, 1)")
        for name in ("nullspace_stiffness", "restoring_stiffness", "yield_speed"):
            require(getattr(self, name) > 0, name, "expected a positive number")


@dataclass
class SafetyCounters:
    """How often each intervention acted (physics steps; the target filters count control steps)."""

    stiffness_capped: int = 0
    task_rerouted: int = 0  # past σ1, the task's push towards the limit moved into the null space
    task_blocked: int = 0  # past σ1, the task's push towards the limit removed (null space too weak)
    nullspace: int = 0  # past σ1, null-space recovery active
    restoring: int = 0  # past σ2 (until back past σ1), restoring torque active
    task_scaled: int = 0  # the task's torque shortened to fit the torque and rate limits
    safety_scaled: int = 0  # σ's own recovery torque shortened to fit the torque limits
    release_refused: int = 0  # control steps in which π's gripper entry would have let go of a held handle

    @property
    def total(self) -> int:
        return sum(getattr(self, f.name) for f in fields(self))
