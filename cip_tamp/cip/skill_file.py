"""A skill on disk: ``<folder>/skill.yaml`` + ``policy.safetensors`` + ``initiation.json``.

Why this shape: YAML a person can read and diff, weights in safetensors (a header and raw tensor bytes,
nothing executable) and JSON data -- no pickles anywhere, so loading a skill someone sent you cannot run
their code. Every file is listed in ``skill.yaml`` with its SHA-256, and weights with every tensor's
shape; loading checks all of it and refuses on the first mismatch with a one-line :class:`SkillFileError`.
Saving is atomic: the folder is written beside the target and renamed into place.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from cip_tamp.atomic import atomic_dir, write_bytes
from cip_tamp.cip.interface import InitiationSet, Policy
from cip_tamp.cip.spec import FileEntry, SkillFiles, SkillSpec
from cip_tamp.cip.weights import TensorWeights
from cip_tamp.errors import CipTampError
from cip_tamp.schema import from_dict, load_yaml, to_dict

if TYPE_CHECKING:  # torch is imported only when weights are written or used (reading them needs numpy only)
    import torch

SKILL_YAML = "skill.yaml"
POLICY_FILE = "policy.safetensors"
INITIATION_FILE = "initiation.json"

# What a pickle-based file starts with: pickle protocol 2+ opcode, or the zip archive torch.save writes.
_PICKLE_MAGIC = (b"\x80", b"PK\x03\x04")


class SkillFileError(CipTampError):
    """A skill folder that is refused: a file missing, a hash or shape mismatch, or a pickle."""

    def __init__(self, path: Path | str, problem: str) -> None:
        self.path, self.problem = str(path), problem
        super().__init__(f"{path}: {problem}")


@dataclass(frozen=True)
class Skill:
    """A skill loaded from disk; satisfies :class:`~cip_tamp.cip.interface.CIP`.

    ``weights`` is the policy's state dict as saved (torch tensors made on first access); ``policy`` stays
    ``None`` until the learning layer binds a network to it (``dataclasses.replace(skill, policy=...)``).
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


def _read_checked(folder: Path, entry: FileEntry) -> bytes:
    path = folder / entry.path
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise SkillFileError(path, "file listed in skill.yaml is missing") from None
    if _sha256(data) != entry.sha256:
        raise SkillFileError(path, f"SHA-256 {_sha256(data)[:12]}... does not match skill.yaml "
                                   f"({entry.sha256[:12]}...); the file was changed -- refused")
    return data


def _load_weights(path: Path, data: bytes, expected: dict[str, tuple[int, ...]]) -> TensorWeights:
    # safetensors: an 8-byte little-endian header length, then a JSON header. Checked first because a
    # valid header length can itself start with the pickle opcode byte 0x80.
    header_ok = len(data) >= 9 and 2 <= struct.unpack("<Q", data[:8])[0] <= len(data) - 8 and data[8:9] == b"{"
    if not header_ok and data.startswith(_PICKLE_MAGIC):
        raise SkillFileError(path, "is a pickle / torch.save archive, which can run code when loaded -- refused; "
                                   "save weights with safetensors (save_skill does)")
    if not header_ok:
        raise SkillFileError(path, "is not a safetensors file -- refused")
    try:
        tensors = TensorWeights(data)
    except ValueError as err:
        raise SkillFileError(path, f"unreadable safetensors file: {err}") from None
    missing, extra = sorted(set(expected) - set(tensors)), sorted(set(tensors) - set(expected))
    if missing or extra:
        raise SkillFileError(path, f"tensors differ from skill.yaml: missing {missing}, unexpected {extra}")
    for name, shape in expected.items():
        if tensors.shapes[name] != shape:
            raise SkillFileError(path, f"tensor '{name}' has shape {list(tensors.shapes[name])}, "
                                       f"skill.yaml says {list(shape)} -- refused")
    return tensors


def read_spec(folder: Path | str) -> SkillSpec:
    """Only ``skill.yaml`` (validated), without reading or checking the other files."""
    folder = Path(folder)
    if not (folder / SKILL_YAML).is_file():
        raise SkillFileError(folder, f"not a skill folder: no {SKILL_YAML} in it (a skill folder holds "
                                     f"{SKILL_YAML}, {POLICY_FILE} and {INITIATION_FILE})")
    return load_yaml(SkillSpec, folder / SKILL_YAML)


def load_skill(folder: Path | str) -> Skill:
    """Load and fully verify a skill folder (schema, hashes, tensor shapes, JSON); never unpickles."""
    folder = Path(folder)
    spec = read_spec(folder)
    weights = initiation = None
    if spec.files.policy is not None:
        data = _read_checked(folder, spec.files.policy)
        weights = _load_weights(folder / spec.files.policy.path, data, spec.files.policy.tensors)
    if spec.files.initiation is not None:
        path = folder / spec.files.initiation.path
        try:
            initiation = json.loads(_read_checked(folder, spec.files.initiation))
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise SkillFileError(path, f"not valid JSON: {err}") from None
        if not isinstance(initiation, dict):
            raise SkillFileError(path, f"expected a JSON object, got {type(initiation).__name__}")
    return Skill(spec, weights, initiation, folder)


def spec_from_dict(data: Mapping[str, Any], source: str = "<skill>") -> SkillSpec:
    """Build a :class:`SkillSpec` from a plain mapping (the Python-API twin of ``skill.yaml``)."""
    return from_dict(SkillSpec, dict(data), source)
