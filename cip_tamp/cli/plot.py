"""``cip-tamp plot runs/... --out curves.png``: the Fig.-3 learning curves of the runs under the folders."""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.learning.plot import load_curves, plot_curves


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("runs", nargs="+", help="run folders, or folders holding run folders")
    parser.add_argument("--out", default="curves.png", help="image to write (default: curves.png)")


def run(args: argparse.Namespace) -> int:
    curves = load_curves([Path(r) for r in args.runs])
    print(f"{sum(len(v) for v in curves.values())} runs, {len(curves)} task x ablation pairs -> "
          f"{plot_curves(curves, Path(args.out))}")
    return 0
