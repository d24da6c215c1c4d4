"""Figures of a URDF tracking experiment (arrays in, figure out): joint positions against the
reference, tracking error |e| (log), torques, and the parameter estimates with their true
values and boxes, one line per controller.

Every function takes :class:`arcbiped.tracking.TrackingResult` values of one robot (same
joints and parameters; time in s, angles in rad, torques in N·m, masses in kg) and returns a
:class:`matplotlib.figure.Figure` with one figure-level legend; nothing here simulates or
writes files. The tracking error is e = q − q_d.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, cast

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from arcbiped.plotting.style import TIME_LABEL, figure_legend
from arcbiped.tracking import TrackingResult

#: One colour and line style per controller, in run order (styles keep coinciding runs, e.g.
#: ARC and AC inside the boundary layer, visible).
COLORS = ("C0", "C1", "C2", "C3", "C4", "C5")
DASHES = ("-", "--", "-.", ":", "-", "--")


def _style(k: int) -> dict[str, Any]:
    return {"color": COLORS[k % len(COLORS)], "ls": DASHES[k % len(DASHES)]}


def _grid(count: int, title: str) -> tuple[Figure, list[Axes]]:
    cols = min(count, 3)
    rows = math.ceil(count / cols)
    fig = Figure(figsize=(4.2 * cols, 2.6 * rows + 0.8), layout="constrained")
    axes = cast(list[Axes], list(fig.subplots(rows, cols, sharex=True, squeeze=False).ravel()))
    for ax in axes[count:]:
        ax.set_visible(False)
    for ax in axes[:count]:
        ax.grid(True, lw=0.3)
    for ax in axes[max(0, count - cols) : count]:
        ax.set_xlabel(TIME_LABEL)
    fig.suptitle(title)
    return fig, list(axes[:count])


def _controller_handles(runs: Sequence[TrackingResult]) -> list[Artist]:
    return [Line2D([], [], **_style(k), label=r.controller) for k, r in enumerate(runs)]


def positions_figure(runs: Sequence[TrackingResult]) -> Figure:
    """One panel per joint: q_i (rad) of each run against the reference q_d,i (dashed)."""
    first = runs[0]
    fig, axes = _grid(len(first.joint_names), f"{first.robot}: joint positions")
    for i, ax in enumerate(axes):
        ax.set_title(first.joint_names[i], fontsize=9)
        ax.plot(first.t, first.q_d[:, i], "k--", lw=1.0)
        for k, r in enumerate(runs):
            ax.plot(r.t, r.q[:, i], **_style(k), lw=0.9)
    handles = [
        Line2D([], [], color="k", ls="--", label="reference $q_d$"),
        *_controller_handles(runs),
    ]
    figure_legend(fig, handles)
    return fig


def error_figure(runs: Sequence[TrackingResult]) -> Figure:
    """One panel per joint: |e_i| (rad, log scale) of each run."""
    first = runs[0]
    fig, axes = _grid(len(first.joint_names), f"{first.robot}: tracking error |q − q_d|")
    for i, ax in enumerate(axes):
        ax.set_title(first.joint_names[i], fontsize=9)
        ax.set_yscale("log")
        for k, r in enumerate(runs):
            e = np.maximum(np.abs(r.error[:, i]), 1e-12)
            ax.plot(r.t, e, **_style(k), lw=0.9)
    figure_legend(fig, _controller_handles(runs))
    return fig


def torques_figure(runs: Sequence[TrackingResult]) -> Figure:
    """One panel per joint: u_i (N·m) of each run, with the URDF effort limit (dotted)."""
    first = runs[0]
    fig, axes = _grid(len(first.joint_names), f"{first.robot}: joint torques")
    for i, ax in enumerate(axes):
        ax.set_title(first.joint_names[i], fontsize=9)
        for k, r in enumerate(runs):
            ax.plot(r.t, r.u[:, i], **_style(k), lw=0.8)
        limit = first.effort_limits[i]
        if np.isfinite(limit):
            for sign in (-1.0, 1.0):
                ax.axhline(sign * limit, color="k", ls=":", lw=0.8)
    handles = [*_controller_handles(runs), Line2D([], [], color="k", ls=":", label="effort limit")]
    figure_legend(fig, handles)
    return fig


def estimates_figure(runs: Sequence[TrackingResult]) -> Figure:
    """One panel per parameter: the estimate each law uses, the true value (black) and the box
    [β_min, β_max] (grey band) with the projection margin ε_β (dotted)."""
    first = runs[0]
    p = len(first.parameter_names)
    fig, axes = _grid(max(p, 1), f"{first.robot}: parameter estimates")
    for c, ax in enumerate(axes[:p]):
        lo, hi, eps = first.beta_min[c], first.beta_max[c], first.eps_beta[c]
        ax.set_title(first.parameter_names[c], fontsize=9)
        ax.axhspan(lo, hi, color="0.9")
        for edge in (lo - eps, hi + eps):
            ax.axhline(edge, color="0.5", ls=":", lw=0.8)
        ax.axhline(first.beta_true[c], color="k", lw=1.2)
        for k, r in enumerate(runs):
            ax.plot(r.t, r.beta_hat[:, c], **_style(k), lw=0.9)
        ax.set_ylabel("kg")
    handles: list[Artist] = [
        *_controller_handles(runs),
        Line2D([], [], color="k", label="true value"),
        Patch(color="0.9", label=r"box $[\beta_{min}, \beta_{max}]$"),
        Line2D([], [], color="0.5", ls=":", label=r"box $\pm\,\varepsilon_\beta$"),
    ]
    figure_legend(fig, handles)
    return fig


def all_figures(runs: Sequence[TrackingResult]) -> dict[str, Figure]:
    """Every figure of an experiment by file stem."""
    figs: dict[str, Figure] = {
        "positions": positions_figure(runs),
        "error": error_figure(runs),
        "torques": torques_figure(runs),
    }
    if runs[0].parameter_names:
        figs["estimates"] = estimates_figure(runs)
    return figs


__all__ = [
    "all_figures",
    "error_figure",
    "estimates_figure",
    "positions_figure",
    "torques_figure",
]
