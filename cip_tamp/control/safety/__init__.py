"""The safety envelope σ: robot-specific, task-general limits on what the controllers command.

Small stages, composed by :class:`SafetyEnvelope` in this order (docs/control.md has why each exists and
what it was measured to prevent):

* target filters, once per control step (:mod:`.targets`): :class:`StiffnessCap`, then :class:`GraspHold`;
* every physics step, on the controller's torque: :class:`JointLimitGuard` (:mod:`.joint_limits`, the
  σ1/σ2 zones in joint-acceleration space), then :class:`TorqueBudget` (:mod:`.torque`, the torque and
  torque-rate limits, met by scaling with the one routine :func:`largest_scale`).

Every intervention is counted in :class:`SafetyCounters` (per step in which it acted).
"""

from cip_tamp.control.safety.config import SafetyConfig, SafetyCounters
from cip_tamp.control.safety.envelope import SafetyEnvelope
from cip_tamp.control.safety.joint_limits import Guarded, JointLimitGuard
from cip_tamp.control.safety.targets import Filtered, GraspHold, StiffnessCap
from cip_tamp.control.safety.torque import Fitted, TorqueBudget, largest_scale

__all__ = [
    "Filtered", "Fitted", "GraspHold", "Guarded", "JointLimitGuard", "SafetyConfig", "SafetyCounters",
    "SafetyEnvelope", "StiffnessCap", "TorqueBudget", "largest_scale",
]
