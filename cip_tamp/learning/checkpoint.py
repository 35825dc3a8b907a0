"""Training checkpoints: one torch file of state dicts and tensors, JSON for everything else.

Why not pickle whole objects: ``torch.load(weights_only=True)`` refuses arbitrary objects, so the file
holds only tensors, state dicts and one JSON string (RNG states, counters, the UCB statistics, metric
rows). Written with :func:`cip_tamp.atomic.write_bytes`, so a run killed mid-write keeps the last one.
"""

from __future__ import annotations

import io
import json
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import torch

from cip_tamp.atomic import write_bytes
from cip_tamp.errors import CipTampError

CHECKPOINT = "checkpoint.pt"


class CheckpointError(CipTampError):
    """A checkpoint that is missing or unreadable."""


def save_checkpoint(folder: Path, agent: dict, buffers: dict[str, dict[str, np.ndarray]], meta: dict[str, Any],
                    torch_rng: torch.Tensor) -> None:
    blob = {"agent": agent, "torch_rng": torch_rng, "meta": json.dumps(meta),
            "buffers": {name: {k: torch.from_numpy(v) for k, v in b.items()} for name, b in buffers.items()}}
    data = io.BytesIO()
    torch.save(blob, data)
    write_bytes(folder / CHECKPOINT, data.getvalue())


def load_checkpoint(folder: Path) -> tuple[dict, dict[str, dict[str, np.ndarray]], dict[str, Any], torch.Tensor]:
    path = folder / CHECKPOINT
    if not path.exists():
        raise CheckpointError(f"{path}: no checkpoint to resume from (run without --resume first)")
    damaged = (f"{path}: unreadable checkpoint, damaged or not written by cip-tamp train ({{}}); move it "
               "away and train without --resume to start over")
    try:
        blob = torch.load(path, weights_only=True)
    except (RuntimeError, EOFError, OSError, pickle.UnpicklingError) as err:  # a damaged or foreign file
        # type only: torch's own text spans lines and advises weights_only=False, which would unpickle
        raise CheckpointError(damaged.format(type(err).__name__)) from None
    try:
        buffers = {name: {k: v.numpy() for k, v in b.items()} for name, b in blob["buffers"].items()}
        return blob["agent"], buffers, json.loads(blob["meta"]), blob["torch_rng"]
    except (KeyError, TypeError, AttributeError, ValueError) as err:
        raise CheckpointError(damaged.format(f"{type(err).__name__}: {err}")) from None
