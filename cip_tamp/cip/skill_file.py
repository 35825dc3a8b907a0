"""A skill on disk: ``<folder>/skill.yaml`` + ``policy.safetensors`` + ``initiation.json``.

Why this shape: YAML a person can read and diff, weights in safetensors (a header and raw tensor bytes,
nothing executable) and JSON data -- no pickles anywhere, so loading a skill someone sent you cannot run
their code. Every file is listed in ``skill.yaml`` with its SHA-256, and weights with every tensor's
shape; loading checks all of it and refuses on the first mismatch with a one-line :class:`SkillFileError`
(sizes, symlinks and the weights' header before any byte is hashed: :mod:`cip_tamp.cip.file_check`).
Saving is atomic: the folder is written beside the target and renamed into place.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from cip_tamp.atomic import atomic_dir, write_bytes
from cip_tamp.cip.file_check import (
    FileLimits,
    SkillFileError,
    check_safetensors,
    read_hashed,
    read_head,
    refuse_symlinks,
    regular_file_size,
)
from cip_tamp.cip.interface import InitiationSet, Policy
from cip_tamp.cip.spec import FileEntry, SkillFiles, SkillSpec
from cip_tamp.cip.weights import TensorWeights
from cip_tamp.schema import from_dict, load_yaml, to_dict

if TYPE_CHECKING:  # torch is imported only when weights are written or used; reading them needs none
    import torch

SKILL_YAML = "skill.yaml"
POLICY_FILE = "policy.safetensors"
INITIATION_FILE = "initiation.json"


@dataclass(frozen=True)
class Skill:
    """A skill loaded from disk; satisfies :class:`~cip_tamp.cip.interface.CIP`.

    ``weights`` is the policy's state dict as saved (torch tensors made on first access) and
    ``initiation_data`` the initiation set's JSON; ``policy`` and ``initiation`` stay ``None`` until the
    skill is about to run (:func:`~cip_tamp.cip.runnable.runnable` builds both from the saved data).
    """

    spec: SkillSpec
    weights: Mapping[str, torch.Tensor] | None = None
    initiation_data: dict[str, Any] | None = None
    root: Path | None = None
    policy: Policy | None = None
    initiation: InitiationSet | None = None

    def success(self, fraction: float) -> bool:
        """β from the declared success test."""
        return self.spec.success.joint(fraction)


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _dump_yaml(spec: SkillSpec) -> bytes:
    header = f"# cip-tamp skill '{spec.name}' v{spec.version}; written by save_skill -- hashes must match.\n"
    return (header + yaml.safe_dump(to_dict(spec), sort_keys=False)).encode()


def save_skill(
    folder: Path | str,
    spec: SkillSpec,
    state_dict: Mapping[str, torch.Tensor] | None = None,
    initiation: Mapping[str, Any] | None = None,
    overwrite: bool = False,
) -> SkillSpec:
    """Write a skill folder atomically; returns ``spec`` with ``files`` (hashes, shapes) filled in.

    ``state_dict`` is a torch ``nn.Module.state_dict()`` (or ``None`` for a scripted π);
    ``initiation`` is JSON-serialisable initiation-set data (e.g. grasp features and outcomes).
    """
    folder = Path(folder)
    policy_entry = initiation_entry = None
    blobs: dict[str, bytes] = {}
    if state_dict is not None:
        from safetensors.torch import save as save_safetensors

        tensors = {k: v.detach().to("cpu").contiguous().clone() for k, v in state_dict.items()}
        blobs[POLICY_FILE] = save_safetensors(tensors, metadata={"skill": spec.name})
        policy_entry = FileEntry(POLICY_FILE, _sha256(blobs[POLICY_FILE]),
                                 {k: tuple(v.shape) for k, v in tensors.items()})
    if initiation is not None:
        blobs[INITIATION_FILE] = json.dumps(initiation, sort_keys=True, allow_nan=False).encode()
        initiation_entry = FileEntry(INITIATION_FILE, _sha256(blobs[INITIATION_FILE]))
    spec = dataclasses.replace(spec, files=SkillFiles(policy_entry, initiation_entry))
    blobs[SKILL_YAML] = _dump_yaml(spec)
    with atomic_dir(folder, overwrite=overwrite) as tmp:
        for name, data in blobs.items():
            write_bytes(tmp / name, data)
    return spec


def _checked_policy(folder: Path, entry: FileEntry, limits: FileLimits, keep: bool) -> bytes | None:
    """Layout (header vs skill.yaml, size) before any hashing; the layout again on the very bytes kept."""
    path = folder / entry.path
    size = regular_file_size(path, limits)
    check_safetensors(path, read_head(path, size), size, entry.tensors)
    data = read_hashed(path, size, entry.sha256, keep)
    if data is not None:
        check_safetensors(path, data, len(data), entry.tensors)
    return data


def _checked_initiation(folder: Path, entry: FileEntry, limits: FileLimits) -> dict[str, Any]:
    path = folder / entry.path
    data = read_hashed(path, regular_file_size(path, limits), entry.sha256, keep=True)
    try:
        initiation = json.loads(data)
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SkillFileError(path, f"not valid JSON: {err}") from None
    if not isinstance(initiation, dict):
        raise SkillFileError(path, f"expected a JSON object, got {type(initiation).__name__}")
    return initiation


def _load_weights(path: Path, data: bytes) -> TensorWeights:
    """The tensors of a file :func:`check_safetensors` has passed (so names and shapes are skill.yaml's),
    parsed by safetensors without torch: torch tensors are made when the weights are first used."""
    try:
        return TensorWeights(data)
    except ValueError as err:
        raise SkillFileError(path, f"unreadable safetensors file: {err}") from None


def read_spec(folder: Path | str, limits: FileLimits | None = None) -> SkillSpec:
    """Only ``skill.yaml`` (validated), without reading or checking the other files."""
    folder = Path(folder)
    if not (folder / SKILL_YAML).is_file():
        raise SkillFileError(folder, f"not a skill folder: no {SKILL_YAML} in it (a skill folder holds "
                                     f"{SKILL_YAML}, {POLICY_FILE} and {INITIATION_FILE})")
    regular_file_size(folder / SKILL_YAML, limits or FileLimits.from_env())
    return load_yaml(SkillSpec, folder / SKILL_YAML)


def _verified(folder: Path, limits: FileLimits | None, keep: bool) -> tuple[SkillSpec, bytes | None, Any]:
    limits = limits or FileLimits.from_env()
    spec = read_spec(folder, limits)
    policy = initiation = None
    if spec.files.policy is not None:
        policy = _checked_policy(folder, spec.files.policy, limits, keep)
    if spec.files.initiation is not None:
        initiation = _checked_initiation(folder, spec.files.initiation, limits)
    return spec, policy, initiation


def verify_skill(folder: Path | str, limits: FileLimits | None = None) -> SkillSpec:
    """Every check :func:`load_skill` makes, but the weights are only streamed through the hash, never
    held in memory (``skills validate`` and ``register`` of a large policy stay small)."""
    return _verified(Path(folder), limits, keep=False)[0]


def load_skill(folder: Path | str, limits: FileLimits | None = None) -> Skill:
    """Load and fully verify a skill folder (schema, sizes, hashes, tensor shapes, JSON); never unpickles.

    ``limits`` caps each file's size (default: :meth:`FileLimits.from_env`)."""
    folder = Path(folder)
    spec, policy, initiation = _verified(folder, limits, keep=True)
    weights = None if policy is None else _load_weights(folder / spec.files.policy.path, policy)
    return Skill(spec, weights, initiation, folder)


def copy_skill_files(source: Path, dest: Path, spec: SkillSpec) -> None:
    """Copy exactly ``skill.yaml`` and the files it lists from ``source`` (a folder without symlinks)
    into ``dest``; nothing else in the folder -- notes, caches, a stray 2 GB file -- comes along."""
    refuse_symlinks(source)
    listed = [entry.path for entry in (spec.files.policy, spec.files.initiation) if entry is not None]
    for name in (SKILL_YAML, *listed):
        shutil.copyfile(source / name, dest / name, follow_symlinks=False)


def spec_from_dict(data: Mapping[str, Any], source: str = "<skill>") -> SkillSpec:
    """Build a :class:`SkillSpec` from a plain mapping (the Python-API twin of ``skill.yaml``)."""
    return from_dict(SkillSpec, dict(data), source)
