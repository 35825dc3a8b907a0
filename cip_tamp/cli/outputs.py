"""Output paths checked before a command does its work, so a run's result is never lost to a bad ``--out``.

Why a probe and not ``os.access``: as root ``os.access`` says yes to ``/proc`` and to read-only mounts.
The nearest existing folder on the way to the output is asked to hold a real (empty, at once removed)
file instead; the folders still missing are left for the command to create, so a refused or a checked
path leaves nothing behind.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from cip_tamp.errors import CipTampError


class OutputPathError(CipTampError):
    """An output path the command could not write to; says which part of it is wrong."""

    def __init__(self, option: str, path: Path, problem: str) -> None:
        self.option, self.path, self.problem = option, path, problem
        super().__init__(f"{option} {path}: {problem}")


def _check_writable_folder(folder: Path, option: str, given: Path) -> None:
    """``folder`` exists and takes new files, or its nearest existing ancestor is a folder that does."""
    existing = next(p for p in (folder, *folder.parents) if os.path.lexists(p))
    if not existing.is_dir():
        where = "is a file, not a folder" if existing == given else f"{existing} is a file, not a folder"
        raise OutputPathError(option, given, f"{where}; give a folder path")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".cip-tamp-probe-")
    except OSError as err:
        raise OutputPathError(option, given, f"cannot write in {existing} ({err.strerror}); "
                                             "give a folder you can write to") from None
    os.close(fd)
    os.unlink(probe)


def output_folder(path: Path | str, option: str = "--out") -> Path:
    """Check an output folder (it may not exist yet): no file in its place, and writable."""
    path = Path(path)
    _check_writable_folder(path, option, path)
    return path


def output_file(path: Path | str, option: str = "--out") -> Path:
    """Check an output file: not a folder, in a folder that exists or can be created and is writable."""
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(option, path, "is a folder, not a file; give a file name")
    _check_writable_folder(path.parent, option, path)
    return path


def image_output(path: Path | str, default_name: str, option: str = "--out") -> Path:
    """The image file a plot command writes for ``path``: ``path/default_name`` for an existing folder,
    ``path.png`` without a suffix (as matplotlib would), else ``path`` in a format matplotlib writes."""
    from matplotlib.backend_bases import FigureCanvasBase

    path = Path(path)
    if path.is_dir():
        path = path / default_name
    elif not path.suffix:
        path = path.with_name(path.name + ".png")
    formats = FigureCanvasBase.get_supported_filetypes()
    if path.suffix[1:].lower() not in formats:
        raise OutputPathError(option, path, f"matplotlib cannot write '{path.suffix}' images; end the name "
                                            f"in one of {', '.join('.' + f for f in sorted(formats))}")
    return output_file(path, option)
