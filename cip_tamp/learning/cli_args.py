"""argparse options generated from a frozen ``Args`` dataclass (cleanrl's idea: the fields document the CLI).

Why generated: the dataclass is the one place a default or a help text (the field's trailing comment)
lives. ``foo_bar`` is ``--foo-bar``; booleans are ``--flag/--no-flag``; a nested dataclass field ``td3``
contributes its own fields as ``--td3-...``.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import typing
from typing import Any, TypeVar

from cip_tamp.schema import InvalidField, option_name

T = TypeVar("T")


def _comments(cls: type) -> dict[str, str]:
    """Trailing ``# ...`` comments of the class body's field lines, as help texts."""
    out = {}
    for line in inspect.getsource(cls).splitlines():
        if ":" in line and "#" in line and "=" in line:
            name = line.split(":")[0].strip()
            if name.isidentifier():
                out[name] = line.split("#", 1)[1].strip()
    return out


def add_dataclass_arguments(parser: argparse.ArgumentParser, cls: type, prefix: str = "") -> None:
    hints, helps = typing.get_type_hints(cls), _comments(cls)
    for f in dataclasses.fields(cls):
        tp, dest = hints[f.name], prefix + f.name
        if dataclasses.is_dataclass(tp):
            add_dataclass_arguments(parser, tp, f"{dest}_")
            continue
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        option = option_name(dest)
        text = f"{helps.get(f.name, '')} (default: {default})".strip()
        if tp is bool:
            parser.add_argument(option, dest=dest, action=argparse.BooleanOptionalAction, default=default, help=text)
        elif typing.get_origin(tp) is typing.Literal:
            parser.add_argument(option, dest=dest, choices=typing.get_args(tp), default=default, help=text)
        elif typing.get_origin(tp) is tuple:
            parser.add_argument(option, dest=dest, nargs="+", type=typing.get_args(tp)[0], default=default, help=text)
        else:
            parser.add_argument(option, dest=dest, type=tp, default=default, help=text)


def dataclass_from_args(cls: type[T], args: argparse.Namespace, prefix: str = "") -> T:
    hints, values = typing.get_type_hints(cls), {}
    for f in dataclasses.fields(cls):
        tp, dest = hints[f.name], prefix + f.name
        if dataclasses.is_dataclass(tp):
            values[f.name] = dataclass_from_args(tp, args, f"{dest}_")
        elif hasattr(args, dest):
            value: Any = getattr(args, dest)
            values[f.name] = tuple(value) if typing.get_origin(tp) is tuple else value
    try:
        return cls(**values)
    except InvalidField as err:  # name the option as typed: a nested field's is prefixed (--td3-n-step)
        raise InvalidField(prefix + err.field, err.problem) from None
