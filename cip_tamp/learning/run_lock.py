"""One ``train`` per run folder: an OS file lock on ``<out>/train.lock``, held while the run runs.

Why ``flock``: two runs into the same ``--out`` would both write its checkpoint and CSVs, and the folder
would end up holding pieces of either. The kernel drops the lock when its file descriptor closes, so a
run that ends, crashes or is killed (SIGKILL too) frees the folder; there is no stale lock to clean up.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from cip_tamp.errors import CipTampError

LOCK = "train.lock"  # holds the pid of the run that has it, as evidence for the one refused


class RunFolderBusy(CipTampError):
    """Another process is training into this run folder."""


class RunFolderLock:
    """Take the folder's lock (creating the folder), or raise :class:`RunFolderBusy` at once."""

    def __init__(self, folder: Path) -> None:
        path = Path(folder) / LOCK
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._file = open(path, "a+")  # noqa: SIM115 -- held for the run: the lock lives with the fd
        except OSError as err:
            raise CipTampError(f"{folder}: cannot be a run folder ({err.strerror or err}); give another --out") from None
        try:
            fcntl.flock(self._file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._file.seek(0)
            holder = self._file.read().strip()
            self._file.close()
            pid = f" (pid {holder})" if holder.isdigit() else ""
            raise RunFolderBusy(f"{folder}: another cip-tamp train{pid} holds this run folder ({path}); wait for "
                                "it to end or give another --out") from None
        self._file.truncate(0)
        self._file.write(f"{os.getpid()}\n")
        self._file.flush()

    def release(self) -> None:
        """Free the folder (closing the file drops the lock); releasing twice is harmless."""
        self._file.close()


__all__ = ["LOCK", "RunFolderBusy", "RunFolderLock"]
