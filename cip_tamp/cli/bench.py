"""``cip-tamp bench NAME``: run ``benchmarks/NAME.py`` and print its figures (``--json``: one object).

Each benchmark module defines ``run(quick: bool = False) -> dict``. They live in ``benchmarks/`` (shipped
as package data) so the scripts a user reads are the ones the command runs.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
from pathlib import Path
from types import ModuleType

from cip_tamp.errors import UnknownNameError
from cip_tamp.paths import data_dir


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


def _print_table(name: str, figures: dict, indent: str = "") -> None:
    for key, value in figures.items():
        if isinstance(value, dict):
            print(f"{indent}{key}:")
            _print_table(name, value, indent + "  ")
        else:
            shown = f"{value:,.4g}" if isinstance(value, float) else str(value)
            print(f"{indent}{key:<32} {shown}")


def run(args: argparse.Namespace) -> int:
    figures = load(args.name).run(quick=args.quick)
    if args.json:
        print(json.dumps(figures, indent=None, default=str))
    else:
        print(f"benchmark {args.name}")
        _print_table(args.name, figures, "  ")
    return 0
