"""Atomic writes: a reader (or a crash) never sees half a file or half a skill folder.

Files go to a temporary sibling, are fsynced and then ``os.replace``-d over the target; folders are
filled in a temporary sibling folder and renamed into place, so a skill on disk is whole or absent.
The temporaries get the modes ``open()``/``mkdir`` would give (0o666 / 0o777 less the umask), not
``mkstemp``'s private 0600/0700, since they become the user's files. The final check-then-rename of a
folder holds an OS lock on its parent, so two writers of one folder cannot both "win".
"""

from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path


def current_umask() -> int:
    """The process umask. Reading it means setting it; 0o077 meanwhile errs on the private side."""
    mask = os.umask(0o077)
    os.umask(mask)
    return mask


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def locked_folder(folder: Path) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``folder`` (blocking): writers of its entries take turns."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temp file + fsync + ``os.replace``)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)


@contextmanager
def atomic_dir(path: Path, overwrite: bool = False,
               check_existing: Callable[[Path], None] | None = None) -> Iterator[Path]:
    """Yield an empty temporary folder; on a clean exit it becomes ``path`` (replacing it if asked).

    ``check_existing(path)`` runs, under the lock, on a folder about to be replaced and may raise to
    keep it; without ``overwrite`` an existing ``path`` raises ``FileExistsError`` (also if another
    writer created it while the temporary folder was being filled).
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp"))
    try:
        os.chmod(tmp, 0o777 & ~current_umask())
        yield tmp
        for child in tmp.rglob("*"):
            if child.is_file():
                with open(child, "rb") as f:
                    os.fsync(f.fileno())
        with locked_folder(path.parent):
            _replace_dir(tmp, path, overwrite, check_existing)
        _fsync_dir(path.parent)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)


def _replace_dir(tmp: Path, path: Path, overwrite: bool,
                 check_existing: Callable[[Path], None] | None) -> None:
    old = None
    if path.exists() or path.is_symlink():
        if not overwrite:
            raise FileExistsError(f"{path} was created by another writer meanwhile; "
                                  f"pass overwrite=True to replace it")
        if check_existing is not None:
            check_existing(path)
        old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".old"))
        os.replace(path, old / path.name)
    os.replace(tmp, path)
    if old is not None:
        shutil.rmtree(old)
