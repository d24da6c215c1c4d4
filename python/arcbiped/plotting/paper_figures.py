"""The per-run figures of the paper's Section V (Fig. 3, Fig. 4): tracking error (linear and
log |e|), parameter estimates, torques (arrays in, figure out).

Every function takes plain numpy arrays (time in s, angles in rad, torques in N·m, masses in
kg; N rows, joints in q order) and returns a :class:`matplotlib.figure.Figure` with one
figure-level legend; nothing here simulates or writes files. The tracking error is
e = q − q_d (docs/model.md §4.1).
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import ArrayLike, NDArray

from arcbiped.plotting.style import (
    ACTUAL,
    IMPACT_LABEL_JOINTS,
    PARAMETER_NAMES,
    TIME_LABEL,
    Style,
    figure_legend,
    impact_handle,
    joint_title,
    mark_impacts,
    positive,
)

Array = NDArray[np.float64]

#: The threshold drawn on the log error panels (rad): the level of ``time_to_threshold`` and
#: ``settling_time`` (docs/metrics.md).
ERROR_THRESHOLD = 0.01


def _joint_grid(title: str) -> tuple[Figure, NDArray[np.object_]]:
    fig = Figure(figsize=(12, 8.6), layout="constrained")
    axes = fig.subplots(3, 3, sharex=True)
    for i, ax in enumerate(axes.flat):
        ax.set_title(joint_title(i), fontsize=9)
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel(TIME_LABEL)
    fig.suptitle(title)
    return fig, axes


def tracking_error_figure(
    t: ArrayLike, q: ArrayLike, q_des: ArrayLike, impacts: Sequence[float], title: str
) -> Figure:
    """Nine panels of the tracking error e_i = q_i − q_d,i (rad) against t (s), linear scale.

    :param t: (N,) s. :param q: (N, 9) rad. :param q_des: (N, 9) rad.
    """
    e = np.asarray(q, dtype=np.float64) - np.asarray(q_des, dtype=np.float64)
    fig, axes = _joint_grid(title)
    for i, ax in enumerate(axes.flat):
        ax.plot(t, e[:, i], **ACTUAL)
        ax.axhline(0.0, color="0.3", lw=0.5)
        mark_impacts(ax, impacts)
        ax.set_ylabel(f"$e_{{{i + 1}}}$ (rad)")
    figure_legend(
        fig,
        [
            Line2D([], [], label=r"tracking error $e = q - q_d$ (rad)", **ACTUAL),
            impact_handle(IMPACT_LABEL_JOINTS),
        ],
    )
    return fig


def tracking_error_log_figure(
    t: ArrayLike, q: ArrayLike, q_des: ArrayLike, impacts: Sequence[float], title: str
) -> Figure:
    """Nine panels of |e_i| = |q_i − q_d,i| (rad) on a log scale, with the 0.01 rad threshold:
    the 1e-3–1e-2 rad level that the linear scale hides under the initial error.

    :param t: (N,) s. :param q: (N, 9) rad. :param q_des: (N, 9) rad.
    """
    e = np.abs(np.asarray(q, dtype=np.float64) - np.asarray(q_des, dtype=np.float64))
    fig, axes = _joint_grid(title)
    for i, ax in enumerate(axes.flat):
        ax.plot(t, positive(e[:, i]), **ACTUAL)
        ax.axhline(ERROR_THRESHOLD, color="C3", ls="--", lw=0.8)
        mark_impacts(ax, impacts)
        ax.set_yscale("log")
        values = positive(e[:, i])
        if np.isfinite(values).any():
            # sign changes of e dip towards 0: keep the axis on the meaningful decades
            ax.set_ylim(bottom=max(float(np.nanmin(values)), 1e-6))
        ax.set_ylabel(f"$|e_{{{i + 1}}}|$ (rad)")
    figure_legend(
        fig,
        [
            Line2D([], [], label=r"$|e_i| = |q_i - q_{d,i}|$ (rad, log scale)", **ACTUAL),
            Line2D([], [], color="C3", ls="--", lw=0.8, label=f"{ERROR_THRESHOLD:g} rad"),
            impact_handle(IMPACT_LABEL_JOINTS),
        ],
    )
    return fig


def estimates_figure(
    t: ArrayLike,
    beta_hat: ArrayLike,
    beta_true: Sequence[float],
    impacts: Sequence[float],
    title: str,
    *,
    beta_hat_raw: ArrayLike | None = None,
    bounds: tuple[Sequence[float], Sequence[float]] | None = None,
) -> Figure:
    """Three panels (m1, m2, mT; kg against t in s): the estimate the law uses, optionally the
    raw adaptation state, the true value and the projection bounds.

    :param beta_hat: (N, 3) the estimate used by the law: β̂_π for a projecting law (ARC),
        the raw β̂ for AC.
    :param beta_hat_raw: (N, 3) the raw β̂ of a projecting law (None: not drawn).
    :param bounds: (β_min, β_max), each (3,), for a law that projects (None: not drawn).
    """
    used = np.asarray(beta_hat, dtype=np.float64)
    raw = None if beta_hat_raw is None else np.asarray(beta_hat_raw, dtype=np.float64)
    projects = bounds is not None
    used_style: Style = {"ls": "-", "lw": 1.4, "color": "C0"}
    raw_style: Style = {"ls": "--", "lw": 1.0, "color": "C1"}
    true_style: Style = {"ls": "-.", "lw": 1.0, "color": "k"}
    bound_style: Style = {"ls": ":", "lw": 1.0, "color": "C3"}
    fig = Figure(figsize=(12, 4.2), layout="constrained")
    axes = fig.subplots(1, 3, sharex=True)
    for j, ax in enumerate(axes):
        ax.plot(t, used[:, j], **used_style)
        if raw is not None:
            ax.plot(t, raw[:, j], **raw_style)
        ax.axhline(beta_true[j], **true_style)
        if bounds is not None:
            ax.axhline(bounds[0][j], **bound_style)
            ax.axhline(bounds[1][j], **bound_style)
        mark_impacts(ax, impacts)
        symbol, words = PARAMETER_NAMES[j]
        ax.set_title(f"{symbol}: {words}", fontsize=9)
        ax.set_xlabel(TIME_LABEL)
        ax.set_ylabel(f"{symbol} (kg)")
        ax.grid(True, lw=0.3)
    used_label = (
        r"projected estimate $\hat\beta_\pi$ (used by the law)"
        if projects
        else r"estimate $\hat\beta$ (used by the law; no projection)"
    )
    handles = [Line2D([], [], label=used_label, **used_style)]
    if raw is not None:
        handles.append(
            Line2D([], [], label=r"raw estimate $\hat\beta$ (adaptation state)", **raw_style)
        )
    handles.append(Line2D([], [], label=r"true value $\beta$", **true_style))
    if bounds is not None:
        handles.append(
            Line2D([], [], label=r"projection bounds $\beta_{\min}$, $\beta_{\max}$", **bound_style)
        )
    handles.append(impact_handle())
    figure_legend(fig, handles)
    fig.suptitle(title)
    return fig


def _off_scale_note(t: Array, u: Array, lo: float, hi: float) -> str | None:
    """ "off scale: −139 N·m at t = 0.060 s" for the largest |u| outside [lo, hi], if any."""
    outside = (u < lo) | (u > hi)
    if not outside.any():
        return None
    k = int(np.argmax(np.where(outside, np.abs(u), -np.inf)))
    return f"off scale: {u[k]:.3g} N·m at t = {t[k]:.3f} s"


def torques_figure(
    t: ArrayLike,
    u: ArrayLike,
    impacts: Sequence[float],
    title: str,
    zoom_after: float | None = None,
) -> Figure:
    """Nine panels of the applied torques u_i (N·m) against t (s).

    :param t: (N,) s. :param u: (N, 9) N·m.
    :param zoom_after: if given, each panel's y-range fits the samples at t ≥ ``zoom_after``
        (the initial-reset transient before it is shaded, and a panel whose values leave that
        range notes the largest one, so the rest of the run stays readable).
    """
    tt = np.asarray(t, dtype=np.float64)
    uu = np.asarray(u, dtype=np.float64)
    fig, axes = _joint_grid(title)
    clipped = False
    for i, ax in enumerate(axes.flat):
        ax.plot(tt, uu[:, i], **ACTUAL)
        mark_impacts(ax, impacts)
        ax.set_ylabel(f"$u_{{{i + 1}}}$ (N·m)")
        late = tt >= zoom_after if zoom_after is not None else np.zeros(len(tt), bool)
        if zoom_after is None or not late.any():
            continue
        lo, hi = float(np.nanmin(uu[late, i])), float(np.nanmax(uu[late, i]))
        pad = 0.08 * (hi - lo) or 1.0
        note = _off_scale_note(tt, uu[:, i], lo - pad, hi + pad)
        if note is None:
            continue
        clipped = True
        ax.set_ylim(lo - pad, hi + pad)
        ax.axvspan(float(tt[0]), zoom_after, color="0.9", zorder=0)
        ax.text(
            0.98, 0.95, note, transform=ax.transAxes, ha="right", va="top", fontsize=7,
            bbox={"facecolor": "white", "edgecolor": "0.7", "lw": 0.5, "pad": 1.5},
        )  # fmt: skip
    handles: list[Artist] = [
        Line2D([], [], label="applied torque $u_i$ (N·m)", **ACTUAL),
        impact_handle(),
    ]
    if clipped:
        handles.append(
            Patch(
                facecolor="0.9",
                label=f"initial-reset transient (t < {zoom_after:.3f} s): y-range fitted to "
                "the rest, the largest off-scale value noted in the panel",
            )
        )
    figure_legend(fig, handles, ncols=2)
    return fig
