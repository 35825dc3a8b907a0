"""Command start-up: ``cip-tamp plan`` and ``cip-tamp --help`` timed as whole processes, as a user waits.

Each command runs ``repeats`` times as ``python -m cip_tamp.cli.main ...`` (this interpreter, the
environment inherited); ``*_median_s`` is the median wall time, ``*_cpu_median_s`` the median CPU time
(user + system) of the child -- the steadier figure on a shared machine. ``plan`` plans the kitchen goal
``(open drawer1)`` over the shipped skills: import time, loading and checking the skills, grounding and
Fast Downward (``plan_planning_s``, as the command reports it, is the part that is not start-up).
"""

from __future__ import annotations

import os
import re
import statistics
import subprocess
import sys
import time

PLAN = ("plan", "--domain", "kitchen", "--goal", "(open drawer1)")
HELP = ("--help",)


def _timed(argv: tuple[str, ...]) -> tuple[float, float, str]:
    """(wall s, child CPU s, stderr) of one ``cip-tamp ARGV`` process; raises if it fails."""
    before = os.times()
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "cip_tamp.cli.main", *argv], check=False, capture_output=True,
                          text=True)
    wall = time.perf_counter() - start
    after = os.times()
    if done.returncode != 0:
        raise RuntimeError(f"cip-tamp {' '.join(argv)} exited {done.returncode}: {done.stderr.strip()}")
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return wall, cpu, done.stderr


def _figures(name: str, argv: tuple[str, ...], repeats: int) -> dict:
    runs = [_timed(argv) for _ in range(repeats)]
    out = {f"{name}_median_s": round(statistics.median(r[0] for r in runs), 3),
           f"{name}_cpu_median_s": round(statistics.median(r[1] for r in runs), 3)}
    planning = [float(m.group(1)) / 1e3 for r in runs if (m := re.search(r"planning (\d+) ms", r[2]))]
    if planning:
        out[f"{name}_planning_s"] = round(statistics.median(planning), 3)
    return out


def run(quick: bool = False) -> dict:
    repeats = 1 if quick else 7
    return {"repeats": repeats, **_figures("plan", PLAN, repeats), **_figures("help", HELP, repeats)}


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick="--quick" in sys.argv)))
