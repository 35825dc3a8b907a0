"""``cip-tamp plot runs/... --out curves.png``: the Fig.-3 learning curves of the runs under the folders.

``--out`` may be a folder (the image is ``curves.png`` in it); the line printed names the file written.
``--best-to-date`` draws the paper's best-to-date success beside the raw curve; ``--table`` also prints the
per-task tables of ``docs/fig3.md``."""

from __future__ import annotations

import argparse
from pathlib import Path

from cip_tamp.cli.outputs import image_output
from cip_tamp.learning.ablation_table import markdown_tables
from cip_tamp.learning.plot import load_curves, plot_curves


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("runs", nargs="+", help="run folders, or folders holding run folders")
    parser.add_argument("--out", default="curves.png",
                        help="image to write, or a folder for curves.png in it (default: curves.png)")
    parser.add_argument("--best-to-date", action="store_true",
                        help="success as each seed's best evaluation so far (the paper's curve), raw dashed beside")
    parser.add_argument("--table", action="store_true",
                        help="also print a Markdown table per task (episodes to 50 %% and 80 %%, final success, "
                             "joint-limit rate; mean ± s.e. over seeds)")


def run(args: argparse.Namespace) -> int:
    out = image_output(args.out, "curves.png")
    curves = load_curves([Path(r) for r in args.runs])
    print(f"{sum(len(v) for v in curves.values())} runs, {len(curves)} task x ablation pairs -> "
          f"{plot_curves(curves, out, best=args.best_to_date)}")
    if args.table:
        print(markdown_tables(curves))
    return 0
