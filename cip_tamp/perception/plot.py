"""A picture of grasp candidates: the part's cloud and gripper frames coloured by probability.

Why a picture: a wrong frame (approach along the bar, fingers through the door) is obvious at a
glance and invisible in a table of quaternions. Every kind of mark has a legend entry and the colours a
colour bar, so the picture reads without this docstring.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import NamedTuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
from matplotlib.lines import Line2D

from cip_tamp.perception.cloud import PartCloud
from cip_tamp.perception.gripper import GripperModel

# Marks of the tried grasps: (marker, colour, legend label) by outcome.
TRIAL_MARKS = {True: ("o", "tab:green", "tried: held"), False: ("X", "tab:red", "tried: not held")}


class Drawn(NamedTuple):
    """What the picture shows, for callers and tests: the colour values and the legend's entries."""

    probabilities: np.ndarray
    legend: list[str]
    colorbar: str


def gripper_lines(gripper: GripperModel) -> np.ndarray:
    """A U-shaped sketch of the open gripper in its frame: (segments, 2, 3)."""
    w, tip = gripper.max_width / 2, gripper.closing_max[2]
    root = min(float(p.vertices[:, 2].min()) for p in gripper.pieces[1:]) if len(gripper.pieces) > 1 else -0.05
    stem = root - 0.4 * (tip - root)
    return np.array([[[0, -w, root], [0, w, root]], [[0, -w, root], [0, -w, tip]], [[0, w, root], [0, w, tip]],
                     [[0, 0, root], [0, 0, stem]]])


def _legend(label: str, others: bool, tried: Mapping[int, bool]) -> list[Line2D]:
    """One proxy per kind of mark actually drawn."""
    entries = [Line2D([], [], ls="", marker=".", color="tab:blue", label="handle cloud (perceived)"),
               Line2D([], [], ls="", marker=".", color="0.7", label="scene points nearby"),
               Line2D([], [], color=plt.get_cmap("RdYlGn")(0.85), lw=1.2, label=f"reachable grasp (colour: {label})")]
    if others:
        entries.append(Line2D([], [], color="0.5", lw=0.6, label="perceived, unreachable grasp"))
    for outcome in (True, False):
        if outcome in tried.values():
            marker, colour, text = TRIAL_MARKS[outcome]
            entries.append(Line2D([], [], ls="", marker=marker, color=colour, label=text))
    return entries


def plot_grasps(path: Path | str, cloud: PartCloud, poses: Sequence[pin.SE3], probabilities: np.ndarray,
                gripper: GripperModel, title: str, others: Sequence[pin.SE3] = (), label: str = "probability",
                tried: Mapping[int, bool] | None = None) -> Drawn:
    """Write a PNG with two views: from the robot's side (-x, slightly above) and obliquely from above.
    ``tried`` marks the grasps (indices into ``poses``) of hold trials by their outcome."""
    tried, probabilities = dict(tried or {}), np.asarray(probabilities, dtype=float)
    sketch = gripper_lines(gripper)
    centre = cloud.points.mean(axis=0)
    scene = cloud.scene[np.linalg.norm(cloud.scene - centre, axis=1) < 0.12]
    fig = plt.figure(figsize=(13, 7))
    cmap = plt.get_cmap("RdYlGn")
    for k, (elev, azim) in enumerate(((10, 180), (45, 220))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.scatter(*scene[::2].T, s=0.5, c="0.7", alpha=0.4)
        ax.scatter(*cloud.points.T, s=2, c="tab:blue")
        for X in others:
            for a, b in sketch:
                ax.plot(*np.column_stack([X.act(a), X.act(b)]), color="0.5", lw=0.4, alpha=0.5)
        for X, prob in sorted(zip(poses, probabilities), key=lambda xp: xp[1]):
            for a, b in sketch:
                ax.plot(*np.column_stack([X.act(a), X.act(b)]), color=cmap(float(prob)), lw=1.2)
        for i, held in tried.items():
            marker, colour, _ = TRIAL_MARKS[held]
            ax.scatter(*poses[i].translation, marker=marker, s=30, c=colour, depthshade=False)
        r = 0.09
        ax.set_xlim(centre[0] - r, centre[0] + r)
        ax.set_ylim(centre[1] - r, centre[1] + r)
        ax.set_zlim(centre[2] - r, centre[2] + r)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=elev, azim=azim)
        ax.locator_params(nbins=4)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
    fig.subplots_adjust(left=0.0, right=0.9, bottom=0.1, top=0.92, wspace=0.0)
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=plt.Normalize(0, 1), cmap=cmap), ax=fig.axes, shrink=0.5,
                       label=label)
    legend = fig.legend(handles=_legend(label, bool(others), tried), loc="lower center", ncol=3, frameon=False)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    drawn = Drawn(probabilities, [t.get_text() for t in legend.get_texts()], bar.ax.get_ylabel())
    plt.close(fig)
    return drawn
