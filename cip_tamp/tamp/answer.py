"""What one engine hands back: a plan as (skill, objects) steps, or none with the reason."""

from __future__ import annotations

from dataclasses import dataclass

Step = tuple[str, tuple[str, ...]]  # skill name, its objects in parameter order


@dataclass(frozen=True)
class EngineAnswer:
    """``steps`` is ``None`` without a plan; ``outcome`` is ``"engine: STATUS"`` for the "no plan" message,
    with unified-planning's status names; ``proven`` says the engine proved the goal unreachable."""

    steps: tuple[Step, ...] | None
    outcome: str
    proven: bool = False
