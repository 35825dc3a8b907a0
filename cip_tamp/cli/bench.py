"""``cip-tamp bench NAME``: run ``benchmarks/NAME.py`` and print its figures (``--json``: one object).

Each benchmark module defines ``run(quick: bool = False) -> dict``. They live in ``benchmarks/`` (shipped
as package data) so the scripts a user reads are the ones the command runs. A benchmark whose ``run``
takes more keywords (``scenes``, ``families``: ``composition``) gets the options of those names; given to
one that does not, they are refused before it starts. Figures with ``"interrupted": true`` (Ctrl-C, the
scenes measured so far) are printed and the command exits 130.
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import json
import sys
from pathlib import Path
from types import ModuleType

from cip_tamp.cli.arg_types import positive_int
from cip_tamp.errors import CipTampError, UnknownNameError
from cip_tamp.paths import data_dir

OPTIONS = ("scenes", "families")  # the options a benchmark's run() may take as keywords


def import_failure(package: str, err: ImportError) -> str:
    """Why an optional comparison ``package`` cannot be used, naming the module that failed to import:
    a ``--no-deps`` install leaves the package present but its own dependencies missing."""
    if isinstance(err, ModuleNotFoundError) and err.name == package:
        return f"{package} not installed"
    if isinstance(err, ModuleNotFoundError) and err.name:
        return f"{package} not importable: No module named '{err.name}'"
    return f"{package} not importable: {err}"


def available() -> list[str]:
    return sorted(p.stem for p in data_dir("benchmarks").glob("*.py") if not p.stem.startswith("_"))


def load(name: str) -> ModuleType:
    path: Path = data_dir("benchmarks") / f"{name}.py"
    if not path.exists():
        raise UnknownNameError("benchmark", name, available())
    spec = importlib.util.spec_from_file_location(f"cip_tamp_benchmark_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", help="benchmark to run: " + ", ".join(available()) if available() else "name")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    parser.add_argument("--quick", action="store_true", help="smaller workload (a smoke run, noisier figures)")
    parser.add_argument("--scenes", type=positive_int, help="composition: scenes per family (default: 10)")
    parser.add_argument("--families", help="composition, motion: families, comma-separated (default: all; "
                        "motion: only those multi-cabinet queries)")


def _print_table(name: str, figures: dict, indent: str = "") -> None:
    for key, value in figures.items():
        if isinstance(value, dict):
            print(f"{indent}{key}:")
            _print_table(name, value, indent + "  ")
        else:
            shown = f"{value:,.4g}" if isinstance(value, float) else str(value)
            print(f"{indent}{key:<32} {shown}")


def _options(args: argparse.Namespace, module: ModuleType) -> dict[str, object]:
    """The given options among :data:`OPTIONS`, refused if the benchmark's ``run`` does not take them."""
    given = {name: getattr(args, name) for name in OPTIONS if getattr(args, name, None) is not None}
    takes = inspect.signature(module.run).parameters
    for name in given:
        if name not in takes:
            raise CipTampError(f"--{name}: benchmark '{args.name}' takes no --{name} "
                               "(see cip-tamp bench --help)")
    return given


def run(args: argparse.Namespace) -> int:
    module = load(args.name)
    figures = module.run(quick=args.quick, **_options(args, module))
    if args.json:
        print(json.dumps(figures, indent=None, default=str))
    else:
        print(f"benchmark {args.name}")
        _print_table(args.name, figures, "  ")
    if figures.get("interrupted"):
        print(f"cip-tamp bench: interrupted; {args.name}'s figures above are of what was measured so far",
              file=sys.stderr)
        return 130
    return 0
