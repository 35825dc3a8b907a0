"""The contact part of an attempt: Γ closes on the handle, then π runs until β or B.

Why apart from the executor: this is what a skill does once the head has put the hand at its grasp --
the executor only decides which grasp, and moves the arm there and away.
"""

from __future__ import annotations

from cip_tamp.action_config import close_action
from cip_tamp.cip.interface import CIP
from cip_tamp.cip.observation import reading_of
from cip_tamp.cip.runnable import runnable
from cip_tamp.cip.runner import PolicyPhase, follow_through, run_policy
from cip_tamp.control import ControlLoop, FailureConfig
from cip_tamp.errors import CipTampError
from cip_tamp.tamp.executor_config import ExecutorConfig
from cip_tamp.tamp.release_hold import return_to
from cip_tamp.tamp.report import Attempt, Failure, Phase


class SkillNotExecutable(CipTampError):
    """A registered skill that can be planned with but not run (no policy bound)."""


def executable(skill: CIP) -> CIP:
    """The skill ready to run (:func:`~cip_tamp.cip.runnable.runnable`): π bound, I rebuilt from its data."""
    try:
        return runnable(skill)
    except CipTampError as err:
        raise SkillNotExecutable(f"skill '{skill.spec.name}' cannot be executed: {err}") from None


def grasp_and_run(loop: ControlLoop, skill: CIP, part: str, config: ExecutorConfig, attempt: Attempt) -> None:
    """Close Γ, check the handle is held, run π (past β by the release margin: letting go moves a part
    back a little; should π turn the part back, the part is returned to where it was deepest, still held);
    ``attempt`` records the phase reached, why it stopped and how far the part opened."""
    attempt.phase = Phase.GRASP
    loop.world.activity.phase = Phase.GRASP.value  # a recording's caption
    for _ in range(config.close_steps):
        loop.step(close_action())
    beta = skill.spec.success.joint
    phase = PolicyPhase(loop, part, beta, FailureConfig(timeout_steps=config.policy_timeout_steps),
                        skill.spec.action.config, reading_of(skill.spec.observation))
    if not phase.held():
        attempt.reason, attempt.detail = Failure.GRASP_FAILED, "the fingers did not close on the handle"
    else:
        attempt.phase = Phase.POLICY
        result, attempt.policy_steps = run_policy(phase, skill.policy)
        attempt.success = result.verdict.success
        if attempt.success:
            followed = follow_through(phase, skill.policy, beta.tightened(config.release_margin),
                                      config.follow_through_steps, config.turn_back_slack)
            attempt.policy_steps += followed.steps
            if followed.turned_back:
                return_to(loop, followed.q_deepest)
        attempt.reason, attempt.detail = result.verdict.reason, result.verdict.detail
        attempt.opened_fraction = phase.fraction()
