"""A 3-D stick-figure strip of a walk."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator
from numpy.typing import ArrayLike


def plot_stick_figure(
    points: ArrayLike,
    segments: Sequence[tuple[int, int]],
    times: ArrayLike | None = None,
    title: str | None = None,
) -> Figure:
    """Poses of the robot in world coordinates, drawn in one 3-D axes (colour = time), with
    the ground line and one legend.

    :param points: (P, K, 3) world positions (m) of K joint points for P poses.
    :param segments: pairs of point indices joined by a line.
    :param times: (P,) pose times (s), for the colour bar; default pose index.
    """
    pts = np.asarray(points, dtype=np.float64)
    npose = pts.shape[0]
    tt = np.arange(npose, dtype=np.float64) if times is None else np.asarray(times, float)
    fig = Figure(figsize=(11, 6))
    ax: Any = fig.add_axes((0.02, 0.06, 0.84, 0.86), projection="3d")
    span = (float(tt.min()), float(tt.max())) if npose else (0.0, 1.0)
    width = span[1] - span[0] or 1.0
    cmap = mpl.colormaps["viridis"]
    for p in range(npose):
        colour = cmap((tt[p] - span[0]) / width)
        for a, b in segments:
            ax.plot(
                [pts[p, a, 0], pts[p, b, 0]],
                [pts[p, a, 1], pts[p, b, 1]],
                [pts[p, a, 2], pts[p, b, 2]],
                color=colour,
                lw=1.2,
            )
    if npose:
        flat = pts.reshape(-1, 3)
        lo, hi = flat.min(axis=0), flat.max(axis=0)
        ax.set_xlim(lo[0] - 0.05, hi[0] + 0.05)
        ax.set_ylim(lo[1] - 0.1, hi[1] + 0.1)
        ax.set_zlim(0.0, max(hi[2], 0.1) + 0.05)
        extent = np.maximum(hi - lo, 1e-3) + np.array([0.1, 0.2, 0.05])
        ax.set_box_aspect(tuple(extent / extent.max()), zoom=1.05)
        ax.yaxis.set_major_locator(MaxNLocator(3))  # round lateral ticks, few enough to read
        # the ground line under the feet
        ax.plot([lo[0] - 0.05, hi[0] + 0.05], [0.0, 0.0], [0.0, 0.0], color="0.6", lw=0.8)
    # labels padded away from the tick labels (the 3-D default overprints them)
    ax.tick_params(labelsize=8)
    ax.set_xlabel("x, walking direction (m)", labelpad=14)
    ax.set_ylabel("y (m)", labelpad=10)
    ax.set_zlabel("z, height (m)", labelpad=8)
    ax.view_init(elev=15, azim=-65)
    sm = mpl.cm.ScalarMappable(cmap=cmap, norm=mpl.colors.Normalize(*span))
    cax = fig.add_axes((0.84, 0.2, 0.02, 0.6))
    fig.colorbar(sm, cax=cax, label="time $t$ (s)" if times is not None else "pose index")
    ax.legend(
        handles=[
            Line2D([], [], color=cmap(0.5), lw=1.2, label="robot pose (colour: time)"),
            Line2D([], [], color="0.6", lw=0.8, label="ground, z = 0"),
        ],
        loc="upper left",
        fontsize=8,
    )
    if title:
        ax.set_title(title)
    return fig
