"""Typed YAML schemas: plain mappings turned into frozen dataclasses, strictly.

Why: every data file a user edits (robots, domains, planner profiles, skills) should fail on load with
one line that names the file, the field and what was expected -- never later, deep inside physics.
Unknown keys are rejected (a typo is not silently ignored), missing fields are named, and each
dataclass validates its own values in ``__post_init__`` through :func:`require`.
"""

from __future__ import annotations

import dataclasses
import types
from pathlib import Path
from typing import Any, Literal, TypeVar, Union, get_args, get_origin, get_type_hints

import yaml

from cip_tamp.errors import ConfigError, FileReadError

T = TypeVar("T")


class InvalidField(ValueError):
    """Raised by a dataclass ``__post_init__``; the loader prefixes the file and the field path."""

    def __init__(self, field: str, problem: str) -> None:
        self.field, self.problem = field, problem
        super().__init__(f"field '{field}': {problem}")


def require(condition: bool, field: str, problem: str) -> None:
    """Validate one field value inside ``__post_init__``."""
    if not condition:
        raise InvalidField(field, problem)


def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", None) or str(tp).replace("typing.", "")


def _convert(value: Any, tp: Any, path: str) -> Any:
    origin = get_origin(tp)
    if tp is Any:
        return value
    if origin in (Union, types.UnionType):
        return _convert_union(value, get_args(tp), path)
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise InvalidField(path, f"expected one of {list(choices)}, got {value!r}")
        return value
    if dataclasses.is_dataclass(tp):
        if isinstance(value, tp):
            return value
        if not isinstance(value, dict):
            raise InvalidField(path, f"expected a mapping ({tp.__name__}), got {type(value).__name__}")
        return _build(tp, value, path)
    if origin is tuple:
        return _convert_tuple(value, get_args(tp), path)
    if origin is dict:
        key_t, val_t = get_args(tp)
        if not isinstance(value, dict):
            raise InvalidField(path, f"expected a mapping, got {type(value).__name__}")
        return {_convert(k, key_t, path): _convert(v, val_t, f"{path}.{k}") for k, v in value.items()}
    if tp in _SCALARS:
        return _convert_scalar(value, tp, path)
    raise TypeError(f"schema type {_type_name(tp)} at {path} is not supported")  # a programming error


def _convert_union(value: Any, options: tuple[Any, ...], path: str) -> Any:
    """``X | None`` as X (or None); a wider union as the first option the value converts to."""
    if value is None and type(None) in options:
        return None
    real = [o for o in options if o is not type(None)]
    if len(real) == 1:
        return _convert(value, real[0], path)
    errors = []
    for option in real:
        try:
            return _convert(value, option, path)
        except InvalidField as err:
            errors.append(err.problem)
    raise InvalidField(path, " or ".join(errors))


def _convert_tuple(value: Any, args: tuple[Any, ...], path: str) -> tuple:
    """``tuple[X, ...]`` of any length, or ``tuple[X, Y]`` of exactly its arguments' length."""
    if not isinstance(value, (list, tuple)):
        raise InvalidField(path, f"expected a list, got {type(value).__name__}")
    if len(args) == 2 and args[1] is Ellipsis:
        return tuple(_convert(v, args[0], f"{path}[{i}]") for i, v in enumerate(value))
    if len(value) != len(args):
        raise InvalidField(path, f"expected a list of {len(args)} values, got {len(value)}")
    return tuple(_convert(v, a, f"{path}[{i}]") for i, (v, a) in enumerate(zip(value, args)))


# what each scalar type accepts (bool is an int to Python, but ``true`` is no number in a config file)
_SCALARS: dict[type, tuple[str, Any]] = {
    float: ("a number", lambda v: not isinstance(v, bool) and isinstance(v, (int, float))),
    int: ("an integer", lambda v: not isinstance(v, bool) and isinstance(v, int)),
    bool: ("true or false", lambda v: isinstance(v, bool)),
    str: ("a string", lambda v: isinstance(v, str)),
}


def _convert_scalar(value: Any, tp: type, path: str) -> Any:
    expected, accepts = _SCALARS[tp]
    if not accepts(value):
        raise InvalidField(path, f"expected {expected}, got {value!r}")
    return float(value) if tp is float else value


def _build(cls: type[T], data: dict[str, Any], prefix: str) -> T:
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(fields))
    where = f"{prefix}." if prefix else ""
    if unknown:
        raise InvalidField(f"{where}{unknown[0]}", f"unknown key; expected one of {sorted(fields)}")
    kwargs = {}
    for name, f in fields.items():
        if name in data:
            kwargs[name] = _convert(data[name], hints[name], f"{where}{name}")
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise InvalidField(f"{where}{name}", "missing; this field is required")
    try:
        return cls(**kwargs)
    except InvalidField as err:
        if prefix and not err.field.startswith(prefix):
            raise InvalidField(f"{where}{err.field}", err.problem) from None
        raise


def from_dict(cls: type[T], data: Any, source: str = "<dict>") -> T:
    """Build ``cls`` from a mapping, raising :class:`ConfigError` naming ``source`` and the field."""
    if not isinstance(data, dict):
        raise ConfigError(source, "<top>", f"expected a mapping, got {type(data).__name__}")
    try:
        return _build(cls, data, "")
    except InvalidField as err:
        raise ConfigError(source, err.field, err.problem) from None


def read_text(path: str | Path, what: str = "file") -> str:
    """A UTF-8 text file's contents; a missing, unreadable or undecodable file is one :class:`FileReadError`
    naming it (``what`` says what the file was meant to be, e.g. ``problem file``)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise FileReadError(str(path), f"{what} not found") from None
    except IsADirectoryError:
        raise FileReadError(str(path), f"is a folder, not a {what}") from None
    except OSError as err:
        raise FileReadError(str(path), f"cannot read it ({err.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[:err.start].count(b"\n") + 1
        raise FileReadError(str(path), f"not UTF-8 text (byte 0x{data[err.start]:02x} on line {line}); "
                                       "save it as UTF-8") from None


def read_yaml(path: str | Path) -> Any:
    """The plain data in one YAML file; every failure is one line naming the file."""
    try:
        return yaml.safe_load(read_text(path))
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(str(path), "<file>", f"not valid YAML{where}: {getattr(err, 'problem', err)}") from None


def load_yaml(cls: type[T], path: str | Path) -> T:
    """Load one YAML file into ``cls``; every failure is one line naming the file (and the field)."""
    return from_dict(cls, read_yaml(path), str(path))


def option_name(field: str) -> str:
    """The command-line option of a config field (``td3_n_step``: ``--td3-n-step``), for parsers and messages."""
    return "--" + field.replace("_", "-")


def to_dict(obj: Any) -> Any:
    """The inverse of :func:`from_dict`: tuples become lists so the result dumps as plain YAML/JSON."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_dict(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_dict(v) for k, v in obj.items()}
    return obj


__all__ = ["InvalidField", "from_dict", "load_yaml", "option_name", "read_text", "read_yaml", "require",
           "to_dict"]
