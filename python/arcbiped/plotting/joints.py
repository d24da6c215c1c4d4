"""Joint trajectories against their reference."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike


def plot_joints(
    t: ArrayLike,
    q: ArrayLike,
    q_des: ArrayLike,
    impact_times: ArrayLike = (),
    joint_names: Sequence[str] | None = None,
    title: str | None = None,
) -> Figure:
    """Nine panels (3 × 3), q_i (solid) and q_d,i (dashed) in rad against t in s, with the
    impact instants as vertical dotted lines.

    :param t: (N,) times, s.
    :param q: (N, 9) joint angles, rad.
    :param q_des: (N, 9) reference, rad.
    :param impact_times: touchdown instants, s.
    :param joint_names: panel titles (default q1 … q9).
    """
    t_arr = np.asarray(t, dtype=np.float64)
    q_arr = np.asarray(q, dtype=np.float64)
    qd_arr = np.asarray(q_des, dtype=np.float64)
    n = q_arr.shape[1] if q_arr.ndim == 2 else 9
    names = list(joint_names) if joint_names is not None else [f"q{i + 1}" for i in range(n)]
    impacts = np.asarray(impact_times, dtype=np.float64).ravel()
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    for i, ax in enumerate(axes.ravel()):
        if i >= n:
            ax.set_visible(False)
            continue
        ax.plot(t_arr, q_arr[:, i], color="C0", lw=1.2, label="q")
        ax.plot(t_arr, qd_arr[:, i], color="C1", lw=1.0, ls="--", label="q_d")
        for ti in impacts:
            ax.axvline(float(ti), color="0.5", lw=0.7, ls=":")
        ax.set_title(f"q{i + 1}: {names[i]}", fontsize=9)
        ax.set_ylabel("rad")
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    axes[0, 0].legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    return fig
