"""A run folder's ``run.json``: the options a run was started with, and how other options differ.

Why one comparison: ``train --resume`` and a re-run ``sweep`` both continue (or reuse) a run that is
already on disk; with other options it would silently become another run, and its ``run.json`` would
then name only the new ones. Both ask :func:`refuse_other_options`, so both refuse the same changes
and name them the same way.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from cip_tamp.learning.checkpoint import CheckpointError
from cip_tamp.schema import option_name

RUN_JSON = "run.json"  # the TrainArgs, so plots and sweeps know what a folder holds
# options a continued run may change: how long it goes on, where it is, and how it reports
RESUMABLE_CHANGES = frozenset({"episodes", "resume", "out", "progress"})
# options newer than some run folders, with the value that reproduces what those runs did
BEFORE_OPTION = {"td3_short_step": 0}


def _flatten(options: dict, prefix: str = "") -> dict:
    """``{"td3": {"n_step": 5}}`` as ``{"td3_n_step": 5}`` (the option's dest), so options compare one by one."""
    flat = {}
    for k, v in options.items():
        flat.update(_flatten(v, f"{prefix}{k}_") if isinstance(v, dict) else {f"{prefix}{k}": v})
    return flat


def option_differences(started: dict[str, Any], given: dict[str, Any]) -> list[str]:
    """``--ucb-c 1.0 (given 2.0)`` for each option of ``given`` a continued run may not change."""
    was = {**BEFORE_OPTION, **_flatten(started)}
    return [f"{option_name(k)} {was[k]} (given {v})" for k, v in _flatten(given).items()
            if k not in RESUMABLE_CHANGES and k in was and was[k] != v]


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


__all__ = ["BEFORE_OPTION", "RESUMABLE_CHANGES", "RUN_JSON", "option_differences", "refuse_other_options"]
