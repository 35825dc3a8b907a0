"""Leaving a part where π got it furthest: the arm, still holding it, goes back there before the release.

Why: past β, π acts where its training episodes never went (they end at β) and may turn the part it holds
back; the follow-through stops then (:func:`~cip_tamp.cip.runner.follow_through`), but the part still
moves with the arm's last pull and swings on when let go. Measured (kitchen_two_right seed 8, door2):
stopped at 0.81 of its travel, it was at 0.79 when the fingers had opened, and at 0.73 from 0.81 in the
next attempt -- while a door at rest when released moved by at most 0.004. Back where it was deepest and
at rest, it is let go past β by the margin it reached.
"""

from __future__ import annotations

import numpy as np

from cip_tamp.control import ControlLoop, ExecutionReport, execute
from cip_tamp.motion.timing import time_parameterize

RETURN_SPEED = 0.1  # fraction of the joints' velocity limits: slow, the hand drags the part along
SETTLE_S = 0.3  # held there so the part comes to rest in the closed hand before it opens


def return_to(loop: ControlLoop, q: np.ndarray) -> ExecutionReport:
    """Track the straight joint line from the arm's configuration to ``q`` with the hand still closed,
    then hold ``q`` for :data:`SETTLE_S`. Both ends held the same handle, so the line drags the part
    back along its joint rather than against it."""
    limits = loop.world.robot.spec.limits
    line = np.stack([loop.world.arm_state()[0], np.asarray(q, dtype=float)])
    trajectory = time_parameterize(line, RETURN_SPEED * np.asarray(limits.velocity),
                                   np.asarray(limits.acceleration or limits.velocity))
    return execute(loop, trajectory, "hold", settle=SETTLE_S)
