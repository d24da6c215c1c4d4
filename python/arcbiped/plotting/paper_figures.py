"""The figures of the paper's Section V and of the case comparison (arrays in, figure out).

Every function takes plain numpy arrays (time in s, angles in rad, torques in N·m, masses in
kg) and returns a :class:`matplotlib.figure.Figure`; nothing here simulates or writes files.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

Array = NDArray[np.float64]

JOINT_LABELS = (
    "q1 stance ankle yaw",
    "q2 stance ankle roll",
    "q3 stance ankle pitch",
    "q4 stance knee",
    "q5 stance hip pitch",
    "q6 stance hip roll",
    "q7 swing hip roll",
    "q8 swing hip pitch",
    "q9 swing knee",
)
PARAMETER_LABELS = ("m1 lower limb", "m2 upper limb", "mT trunk")


def _mark_impacts(ax: Axes, impacts: Sequence[float]) -> None:
    for t in impacts:
        ax.axvline(t, color="0.6", lw=0.6, ls=":")


def tracking_error_figure(
    t: Array, q: Array, q_des: Array, impacts: Sequence[float], title: str
) -> Figure:
    """Nine panels of the tracking error e_i = q_i − q_d,i (rad)."""
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    for i, ax in enumerate(axes.flat):
        ax.plot(t, q[:, i] - q_des[:, i], lw=0.9)
        ax.axhline(0.0, color="0.3", lw=0.5)
        _mark_impacts(ax, impacts)
        ax.set_title(f"e{i + 1} ({JOINT_LABELS[i][3:]})", fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(title)
    return fig


def estimates_figure(
    t: Array,
    beta_hat: Array,
    beta_true: Sequence[float],
    beta_min: Sequence[float],
    beta_max: Sequence[float],
    impacts: Sequence[float],
    title: str,
) -> Figure:
    """Three panels: the estimate β̂_π,j (kg), true value and bounds. beta_hat: (N, 3)."""
    fig = Figure(figsize=(12, 3.5), layout="constrained")
    axes = fig.subplots(1, 3, sharex=True)
    for j, ax in enumerate(axes):
        ax.plot(t, beta_hat[:, j], lw=1.0, label="estimate")
        ax.axhline(beta_true[j], color="C2", ls="--", lw=1.0, label="true")
        ax.axhline(beta_min[j], color="C3", ls=":", lw=0.8, label="bounds")
        ax.axhline(beta_max[j], color="C3", ls=":", lw=0.8)
        _mark_impacts(ax, impacts)
        ax.set_title(PARAMETER_LABELS[j], fontsize=9)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("kg")
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    return fig


def torques_figure(t: Array, u: Array, impacts: Sequence[float], title: str) -> Figure:
    """Nine panels of the joint torques u_i (N·m). u: (N, 9)."""
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    for i, ax in enumerate(axes.flat):
        ax.plot(t, u[:, i], lw=0.8)
        _mark_impacts(ax, impacts)
        ax.set_title(f"u{i + 1} ({JOINT_LABELS[i][3:]})", fontsize=9)
        ax.set_ylabel("N·m", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(title)
    return fig


def comparison_figure(runs: Mapping[str, tuple[Array, Array, Array]], title: str) -> Figure:
    """Two panels over time for each named run (t, ‖e‖∞ rad, ‖u‖₂ N·m): tracking error on a
    log scale and torque norm."""
    fig = Figure(figsize=(10, 7), layout="constrained")
    ax_e, ax_u = fig.subplots(2, 1, sharex=True)
    for name, (t, e_inf, u_norm) in runs.items():
        ax_e.semilogy(t, np.maximum(e_inf, 1e-12), lw=1.0, label=name)
        ax_u.plot(t, u_norm, lw=0.8, label=name)
    ax_e.axhline(0.01, color="0.4", ls=":", lw=0.8)
    ax_e.set_ylabel("‖e‖∞ (rad)")
    ax_u.set_ylabel("‖u‖₂ (N·m)")
    ax_u.set_xlabel("t (s)")
    ax_e.legend(fontsize=8)
    fig.suptitle(title)
    return fig
