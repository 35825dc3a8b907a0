"""A run folder's ``run.json``: the options a run was started with, and how other options differ.

Why one comparison: ``train --resume`` and a re-run ``sweep`` both continue (or reuse) a run that is
already on disk; with other options it would silently become another run, and its ``run.json`` would
then name only the new ones. Both ask :func:`refuse_other_options`, so both refuse the same changes
and name them the same way.

A run folder older than an option has a ``run.json`` without it. Such an option is compared with the
value that reproduces what runs before it did (:data:`BEFORE_OPTION`), so ``--resume`` of an old run
goes on only with the options it really had; an option missing without a known earlier value is
refused ("not recorded"), never ignored.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from cip_tamp.action_config import WORLD_READING
from cip_tamp.learning.checkpoint import CheckpointError
from cip_tamp.schema import option_name

RUN_JSON = "run.json"  # the TrainArgs, so plots and sweeps know what a folder holds
# options a continued run may change: how long it goes on, where it is, and how it reports
RESUMABLE_CHANGES = frozenset({"episodes", "resume", "out", "progress"})
# options newer than some run folders (docs/results), with the value that reproduces what those runs did:
# the code's behaviour before the commit that added the option (git log -S'<field>' finds it)
BEFORE_OPTION = {
    "action_frame": WORLD_READING.frame,  # actions were read in world axes
    "ucb_c": 1.0,  # the UCB's exploration weight was fixed at 1
    "grasp_start_shaping": True,  # Φ shaped every start, from a grasp too
    "td3_n_step": 1,  # one-step targets
    "td3_short_step": 0,  # no second, shorter transition
    "td3_critic_layer_norm": False,
    "td3_deployed_actor": "online",  # the last online actor was evaluated and saved
    "domain": "", "skill": "", "definitions": "",  # the skill was named by --task alone
    "observation_frame": "base", "observation_joints": True,  # π saw all 35 entries in the robot base's frame
}
NOT_RECORDED = "not recorded"  # an option missing from run.json without a known earlier value


def _flatten(options: dict, prefix: str = "") -> dict:
    """``{"td3": {"n_step": 5}}`` as ``{"td3_n_step": 5}`` (the option's dest), so options compare one by one."""
    flat = {}
    for k, v in options.items():
        flat.update(_flatten(v, f"{prefix}{k}_") if isinstance(v, dict) else {f"{prefix}{k}": v})
    return flat


def option_differences(started: dict[str, Any], given: dict[str, Any]) -> list[str]:
    """``--ucb-c 1.0 (given 2.0)`` for each option of ``given`` a continued run may not change
    (``--ucb-c not recorded (given 2.0)`` for one its ``run.json`` lacks, see the module's docstring)."""
    was = {**BEFORE_OPTION, **_flatten(started)}
    changed = {k: v for k, v in _flatten(given).items()
               if k not in RESUMABLE_CHANGES and was.get(k, NOT_RECORDED) != v}
    return [f"{option_name(k)} {was.get(k, NOT_RECORDED)} (given {v})" for k, v in changed.items()]


def refuse_other_options(folder: Path, given: dict[str, Any], advice: str) -> None:
    """Raise :class:`CheckpointError` when ``folder``'s run was started with other options than
    ``given`` (``to_dict`` of its TrainArgs); ``advice`` ends the message (what to do instead)."""
    path = folder / RUN_JSON
    if not path.exists():
        return
    try:
        started = json.loads(path.read_text())
    except (ValueError, UnicodeDecodeError):
        started = None
    if not isinstance(started, dict):
        raise CheckpointError(f"{path}: not readable JSON; it records the run's options, restore it or "
                              "give another --out")
    changed = option_differences(started, given)
    if changed:
        raise CheckpointError(f"{folder}: this run was started with {', '.join(changed)}; {advice}")


__all__ = ["BEFORE_OPTION", "NOT_RECORDED", "RESUMABLE_CHANGES", "RUN_JSON", "option_differences",
           "refuse_other_options"]
