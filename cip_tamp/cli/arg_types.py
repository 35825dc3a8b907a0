"""argparse types the commands share: a value out of range is refused while parsing, in one line (exit 2),
before any work starts -- a negative seed used to surface as a numpy traceback from inside the scene."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None


def non_negative_int(text: str) -> int:
    """A seed or a count that may be 0."""
    number = _integer(text)
    if number < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {number}")
    return number


def positive_int(text: str) -> int:
    """A count that must be at least 1."""
    number = _integer(text)
    if number < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {number}")
    return number


def rate(text: str) -> float:
    """A fraction in [0, 1], e.g. a success rate."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a rate from 0 to 1, got '{text}'") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a rate from 0 to 1, got {value:g}")
    return value


def domain_arg(text: str) -> str:
    """``--domain``: a shipped domain's name as given, or a domain folder the user made, as an absolute path
    (:func:`cip_tamp.paths.domain_folder`), so a run records where it is and Ray workers find it. Whether it
    is a domain the loaders say, as one line, before any work."""
    from cip_tamp.paths import domain_folder, is_domain_path

    return str(domain_folder(text)) if is_domain_path(text) else text


def narrow_type(parser: argparse.ArgumentParser, option: str, type_: Callable[[str], Any]) -> None:
    """Parse an already declared option (e.g. one generated from a config dataclass) with ``type_``, so the
    dataclass stays the one place of its default and help."""
    action = next((a for a in parser._actions if option in a.option_strings), None)
    if action is None:
        raise ValueError(f"{parser.prog} has no option {option}")  # a programming error
    action.type = type_
