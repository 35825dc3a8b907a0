"""Checks on a skill's files that run before, or while, their bytes are read.

Why before: a listed file may be a symlink out of the folder, far too large, or not the tensors
``skill.yaml`` declares; each is refused from metadata (``lstat``, the size, the safetensors header)
before its body is read. The body is then hashed in chunks, so verifying a 2 GB policy does not hold
2 GB in memory. Nothing here unpickles: a pickle is recognised by its first bytes and refused.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import stat
import struct
from dataclasses import dataclass
from pathlib import Path

from cip_tamp.errors import CipTampError

MAX_FILE_ENV = "CIP_TAMP_MAX_SKILL_FILE_MB"
DEFAULT_MAX_FILE_MB = 512  # larger than any policy cip-tamp trains by ~1000x; a bigger file is a mistake
_CHUNK = 1 << 20
_MAX_HEADER = 100 << 20  # safetensors' own limit on the JSON header
# What a pickle-based file starts with: pickle protocol 2+ opcode, or the zip archive torch.save writes.
_PICKLE_MAGIC = (b"\x80", b"PK\x03\x04")
_DTYPE_BYTES = {"BOOL": 1, "U8": 1, "I8": 1, "F8_E5M2": 1, "F8_E4M3": 1, "I16": 2, "U16": 2, "F16": 2,
                "BF16": 2, "I32": 4, "U32": 4, "F32": 4, "I64": 8, "U64": 8, "F64": 8}


class SkillFileError(CipTampError):
    """A skill folder that is refused: a file missing, a hash or shape mismatch, or a pickle."""

    def __init__(self, path: Path | str, problem: str) -> None:
        self.path, self.problem = str(path), problem
        super().__init__(f"{path}: {problem}")


@dataclass(frozen=True)
class FileLimits:
    """How large one skill file may be; ``CIP_TAMP_MAX_SKILL_FILE_MB`` (whole MiB) changes it."""

    max_file_mb: int = DEFAULT_MAX_FILE_MB

    @classmethod
    def from_env(cls) -> FileLimits:
        raw = os.environ.get(MAX_FILE_ENV)
        if raw is None:
            return cls()
        try:
            mb = int(raw)
        except ValueError:
            mb = 0
        if mb < 1:
            raise CipTampError(f"{MAX_FILE_ENV}={raw!r}: expected a whole number of MiB >= 1 (the cap on one "
                               f"skill file's size; default {DEFAULT_MAX_FILE_MB})")
        return cls(mb)


def regular_file_size(path: Path, limits: FileLimits) -> int:
    """The size of ``path``, refused unless it is a regular file (not a symlink) within the cap."""
    try:
        info = os.lstat(path)
    except FileNotFoundError:
        raise SkillFileError(path, "file listed in skill.yaml is missing") from None
    if stat.S_ISLNK(info.st_mode):
        raise SkillFileError(path, "is a symlink; a skill's files must be regular files inside its folder "
                                   "(a link can point anywhere) -- refused")
    if not stat.S_ISREG(info.st_mode):
        raise SkillFileError(path, "is not a regular file -- refused")
    if info.st_size > limits.max_file_mb << 20:
        raise SkillFileError(path, f"is {info.st_size / 2**20:.0f} MiB, over the {limits.max_file_mb} MiB "
                                   f"cap on a skill file -- refused before reading it; if it is genuine, "
                                   f"raise the cap with {MAX_FILE_ENV}=N")
    return info.st_size


def refuse_symlinks(folder: Path) -> None:
    """Refuse a folder with a symlink anywhere in it: copying it could pull in files from outside."""
    for root, dirs, files in os.walk(folder):
        for name in sorted(dirs + files):
            if (Path(root) / name).is_symlink():
                raise SkillFileError(Path(root) / name, "is a symlink; a skill folder may hold none (a link "
                                                        "can point outside it) -- refused")


def read_hashed(path: Path, size: int, sha256: str, keep: bool) -> bytes | None:
    """Stream ``path`` through SHA-256 in chunks, refuse a mismatch; the bytes only if ``keep``."""
    digest, chunks, total = hashlib.sha256(), [], 0
    with open(path, "rb") as f:
        while chunk := f.read(_CHUNK):
            total += len(chunk)
            if total > size:
                raise SkillFileError(path, f"grew beyond its {size} bytes while being read -- refused")
            digest.update(chunk)
            if keep:
                chunks.append(chunk)
    if digest.hexdigest() != sha256:
        raise SkillFileError(path, f"SHA-256 {digest.hexdigest()[:12]}... does not match skill.yaml "
                                   f"({sha256[:12]}...); the file was changed -- refused")
    return b"".join(chunks) if keep else None


def read_head(path: Path, size: int) -> bytes:
    """The first bytes of a safetensors file: its 8-byte length and the JSON header (at most 100 MiB)."""
    with open(path, "rb") as f:
        prefix = f.read(8)
        length = struct.unpack("<Q", prefix)[0] if len(prefix) == 8 else 0
        return prefix + f.read(max(0, min(length, size - 8, _MAX_HEADER)))


def check_safetensors(path: Path, head: bytes, size: int, expected: dict[str, tuple[int, ...]]) -> None:
    """Refuse a weights file unless its header lists exactly ``expected`` and its size is what those
    tensors make (8 + header + every tensor's bytes). ``head`` is the file's start (or all of it)."""
    # Checked first because a valid header length can itself start with the pickle opcode byte 0x80.
    length = struct.unpack("<Q", head[:8])[0] if len(head) >= 9 else 0
    if not (2 <= length <= min(size - 8, _MAX_HEADER) and head[8:9] == b"{" and len(head) >= 8 + length):
        if head.startswith(_PICKLE_MAGIC):
            raise SkillFileError(path, "is a pickle / torch.save archive, which can run code when loaded -- "
                                       "refused; save weights with safetensors (save_skill does)")
        raise SkillFileError(path, "is not a safetensors file -- refused")
    try:
        header = json.loads(head[8:8 + length])
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SkillFileError(path, f"unreadable safetensors header: {err}") from None
    if not isinstance(header, dict):
        raise SkillFileError(path, "unreadable safetensors header: not a JSON object")
    header.pop("__metadata__", None)
    missing, extra = sorted(set(expected) - set(header)), sorted(set(header) - set(expected))
    if missing or extra:
        raise SkillFileError(path, f"tensors differ from skill.yaml: missing {missing}, unexpected {extra}")
    spans = sorted(_tensor_span(path, name, header[name], shape) for name, shape in expected.items())
    end = 0
    for start, stop in spans:
        if start != end:
            raise SkillFileError(path, "tensor data offsets leave a gap or overlap -- refused")
        end = stop
    if size != 8 + length + end:
        raise SkillFileError(path, f"is {size} bytes, but the {len(expected)} tensors skill.yaml lists (with "
                                   f"the header's dtypes) make a {8 + length + end} bytes file -- refused")


def _tensor_span(path: Path, name: str, info: object, shape: tuple[int, ...]) -> tuple[int, int]:
    """``(start, stop)`` of one tensor's bytes, checked against its dtype and ``skill.yaml``'s shape."""
    if not isinstance(info, dict) or info.get("dtype") not in _DTYPE_BYTES:
        raise SkillFileError(path, f"tensor '{name}': no known dtype in the safetensors header -- refused")
    found = info.get("shape")
    if not isinstance(found, list) or tuple(found) != shape:
        raise SkillFileError(path, f"tensor '{name}' has shape {found}, skill.yaml says {list(shape)} "
                                   f"-- refused")
    offsets = info.get("data_offsets")
    nbytes = math.prod(shape) * _DTYPE_BYTES[info["dtype"]]
    if not (isinstance(offsets, list) and len(offsets) == 2 and all(isinstance(o, int) for o in offsets)
            and offsets[1] - offsets[0] == nbytes):
        raise SkillFileError(path, f"tensor '{name}': data_offsets {offsets} do not hold {nbytes} bytes "
                                   f"-- refused")
    return offsets[0], offsets[1]
