"""``cip-tamp info``: what this installation knows (robots, domains, data folder)."""

from __future__ import annotations

import argparse

from cip_tamp.paths import data_dir, data_root
from cip_tamp.robot.spec import available_robots


def add_arguments(parser: argparse.ArgumentParser) -> None:
    del parser  # no options


def run(args: argparse.Namespace) -> int:
    domains = sorted(p.parent.name for p in data_dir("domains").glob("*/scene.yaml"))
    print(f"data folder: {data_root()}")
    print(f"robots:      {', '.join(available_robots())}")
    print(f"domains:     {', '.join(domains)}")
    return 0
