"""Where the user-editable data lives: ``domains/``, ``skills/``, ``planner/``.

Why one place: in a checkout (or an editable install) the data sits beside the package; in a wheel
built by ``pip install .`` it is shipped inside the package as ``cip_tamp/_data/``. Everything else
asks :func:`data_dir` and never guesses paths itself. ``CIP_TAMP_DATA`` overrides both.
"""

from __future__ import annotations

import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_root() -> Path:
    """The folder that holds ``domains/``, ``skills/`` and ``planner/``."""
    override = os.environ.get("CIP_TAMP_DATA")
    if override:
        return Path(override)
    shipped = _PACKAGE / "_data"
    return shipped if shipped.is_dir() else _PACKAGE.parent


def data_dir(kind: str) -> Path:
    """``data_dir("domains")`` and friends."""
    return data_root() / kind


def domain_folder(name_or_path: str | Path) -> Path:
    """A domain's folder: a path (a value with a ``/``, or a folder that holds a ``scene.yaml``), made
    absolute, or else a name in the data folder's ``domains/``. Why paths too: a pip-installed user cannot
    write into the package's ``domains/``, so every command that takes a domain name takes a folder the
    user made. Absolute, because training, Ray workers and subprocesses may run from another folder.
    Whether the folder is a domain is for the loaders to say (:func:`cip_tamp.scene.domain.domain_dir`)."""
    text = str(name_or_path)
    path = Path(text).expanduser()
    if "/" in text or os.sep in text or (path / "scene.yaml").is_file():
        return path.resolve()
    return data_dir("domains") / text


def is_domain_path(name_or_path: str | Path) -> bool:
    """Whether a ``--domain`` value names a folder the user made rather than a shipped domain."""
    return domain_folder(name_or_path) != data_dir("domains") / Path(str(name_or_path)).name


def resolve_resource(uri: str, base: Path | None = None) -> Path:
    """Resolve ``pybullet_data://franka_panda/panda.urdf``, ``data://domains/...`` or a plain path."""
    if uri.startswith("pybullet_data://"):
        import pybullet_data

        return Path(pybullet_data.getDataPath()) / uri.removeprefix("pybullet_data://")
    if uri.startswith("data://"):
        return data_root() / uri.removeprefix("data://")
    path = Path(uri)
    return path if path.is_absolute() or base is None else base / path


def user_skills_dir() -> Path:
    """The user's own skill library: ``$CIP_TAMP_SKILLS``, else ``$XDG_DATA_HOME/cip-tamp/skills``, else
    ``~/.local/share/cip-tamp/skills`` (the XDG default). Why not ``data_dir("skills")``: in a pip-installed
    cip-tamp that is inside site-packages, which is not the user's to write and a reinstall replaces. The
    folder need not exist (an empty library); ``skills register`` creates it."""
    override = os.environ.get("CIP_TAMP_SKILLS")
    if override:
        return Path(override).expanduser()
    xdg = os.environ.get("XDG_DATA_HOME", "")
    base = Path(xdg) if os.path.isabs(xdg) else Path.home() / ".local" / "share"  # XDG: ignore a relative one
    return base / "cip-tamp" / "skills"
