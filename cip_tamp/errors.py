"""Exceptions shared by every layer.

Each one carries the evidence a user needs to act, and its ``str`` is one line: what is wrong and
what to do about it. The CLI prints that line and exits with code 2.
"""

from __future__ import annotations


class CipTampError(Exception):
    """Base of every error cip-tamp raises on purpose (bad input, failed plans, refused files)."""


class ConfigError(CipTampError):
    """A YAML file (robot, domain, planner profile, skill) does not match its schema."""

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source, self.field, self.problem = source, field, problem
        super().__init__(f"{source}: field '{field}': {problem}")


class UnknownNameError(CipTampError, KeyError):
    """A name (robot, domain, skill, object, predicate) that is not registered; lists the valid ones."""

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...]) -> None:
        import difflib

        self.kind, self.name, self.known = kind, name, list(known)
        close = difflib.get_close_matches(name, self.known, n=1)
        hint = f" Did you mean '{close[0]}'?" if close else ""
        super().__init__(f"unknown {kind} '{name}'; known: {', '.join(sorted(self.known)) or '(none)'}.{hint}")

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return self.args[0]


class FileReadError(CipTampError):
    """A file that cannot be read as text (missing, a folder, not permitted, not UTF-8); names the file."""

    def __init__(self, path: str, problem: str) -> None:
        self.path, self.problem = path, problem
        super().__init__(f"{path}: {problem}")
