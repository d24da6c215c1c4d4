"""Joint trajectories against their reference (arrays in, figure out)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike

from arcbiped.plotting.style import (
    ACTUAL,
    IMPACT_LABEL_JOINTS,
    REFERENCE,
    TIME_LABEL,
    figure_legend,
    impact_handle,
    joint_title,
    mark_impacts,
)


def plot_joints(
    t: ArrayLike,
    q: ArrayLike,
    q_des: ArrayLike,
    impact_times: ArrayLike = (),
    joint_names: Sequence[str] | None = None,
    title: str | None = None,
) -> Figure:
    """Nine panels (3 × 3), q_i (solid) and q_d,i (dashed) in rad against t in s, with the
    impact instants as dotted verticals and one legend for the figure.

    :param t: (N,) times, s.
    :param q: (N, 9) joint angles, rad (each row in its step's stance coordinates).
    :param q_des: (N, 9) reference, rad.
    :param impact_times: touchdown instants, s.
    :param joint_names: joint names in q order (default the names of docs/conventions.md;
        underscores are shown as spaces).
    """
    t_arr = np.asarray(t, dtype=np.float64)
    q_arr = np.asarray(q, dtype=np.float64)
    qd_arr = np.asarray(q_des, dtype=np.float64)
    n = q_arr.shape[1] if q_arr.ndim == 2 else 9
    fig = Figure(figsize=(12, 8.6), layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    for i, ax in enumerate(axes.ravel()):
        if i >= n:
            ax.set_visible(False)
            continue
        ax.plot(t_arr, q_arr[:, i], **ACTUAL)
        ax.plot(t_arr, qd_arr[:, i], **REFERENCE)
        mark_impacts(ax, impact_times)
        ax.set_title(joint_title(i, joint_names), fontsize=9)
        ax.set_ylabel(f"$q_{{{i + 1}}}$ (rad)")
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel(TIME_LABEL)
    figure_legend(
        fig,
        [
            Line2D([], [], label="actual $q_i$", **ACTUAL),
            Line2D([], [], label="reference $q_{d,i}$", **REFERENCE),
            impact_handle(IMPACT_LABEL_JOINTS),
        ],
    )
    if title:
        fig.suptitle(title)
    return fig
