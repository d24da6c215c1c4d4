"""Several runs side by side (Cases 1–4, the Fig. 4 variants): ‖e‖∞ on a log scale and ‖u‖₂
against time, one line style per run, a failed run's end marked with × and its outcome
(arrays in, figure out).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike

from arcbiped.plotting.style import MARKERS, RUN_STYLES, TIME_LABEL, Style, figure_legend, positive


@dataclass(frozen=True)
class ComparisonRun:
    """One run of a comparison figure.

    ``t``, ``e_inf`` and ``u_norm`` are (N,): time (s), ‖q − q_d‖∞ (rad), ‖u‖₂ (N·m).
    """

    #: Legend text naming the run and its gains, e.g. "Case 2 AC (K_ξ = 60 I)" (mathtext).
    label: str
    t: ArrayLike
    e_inf: ArrayLike
    u_norm: ArrayLike
    #: "completed" or the failure kind ("fell", "scuffed", …).
    outcome: str = "completed"
    #: When the run ended early (s); None for a completed run.
    failure_t: float | None = None
    #: Touchdown times T_{k+1} (s) and ‖e‖∞ just before each (rad), (K,) each: the per-step
    #: final error (``e_final_inf``), readable over many steps where the curves overlap.
    step_end_t: ArrayLike = ()
    step_end_e: ArrayLike = ()


def comparison_figure(runs: Sequence[ComparisonRun], title: str, threshold: float = 0.01) -> Figure:
    """Three panels sharing t (s): ‖e‖∞ (rad, log) with the ``threshold`` line; ‖e‖∞ just
    before each touchdown (rad, log, one marker per step); ‖u‖₂ (N·m, log: the initial-reset
    peak and the walking level both stay readable). A run that ended early gets × at its last
    sample in the first and last panels, annotated with its outcome."""
    fig = Figure(figsize=(11, 10), layout="constrained")
    ax_e, ax_s, ax_u = fig.subplots(3, 1, sharex=True)
    handles: list[Line2D] = []
    failed = False
    for k, run in enumerate(runs):
        t = np.asarray(run.t, dtype=np.float64)
        e = positive(run.e_inf)
        u = positive(run.u_norm)
        style: Style = {"color": f"C{k % 10}", "ls": RUN_STYLES[k % len(RUN_STYLES)], "lw": 1.1}
        ax_e.plot(t, e, **style)
        ax_u.plot(t, u, **style)
        marker = MARKERS[k % len(MARKERS)]
        step_t = np.asarray(run.step_end_t, dtype=np.float64).ravel()
        if step_t.size:
            ax_s.plot(step_t, positive(run.step_end_e), marker=marker, ms=4, **style)
        label = run.label
        if run.outcome != "completed" and len(t):
            failed = True
            when = float(t[-1]) if run.failure_t is None else run.failure_t
            label += f" — {run.outcome.replace('_', ' ')} at t = {when:.2f} s"
            for ax, y in ((ax_e, e), (ax_u, u)):
                last = y[np.isfinite(y)]
                if not last.size:
                    continue
                ax.plot([when], [last[-1]], "x", color=style["color"], ms=9, mew=2, zorder=5)
                ax.annotate(
                    run.outcome.replace("_", " "),
                    (when, float(last[-1])),
                    xytext=(6, 6),
                    textcoords="offset points",
                    fontsize=8,
                    color=style["color"],
                )
        handles.append(Line2D([], [], label=label, marker=marker, ms=4, **style))
    for ax in (ax_e, ax_s):
        ax.axhline(threshold, color="0.3", ls=(0, (1, 3)), lw=0.9)
    handles.append(
        Line2D([], [], color="0.3", ls=(0, (1, 3)), lw=0.9, label=f"{threshold:g} rad threshold")
    )
    if failed:
        handles.append(
            Line2D(
                [], [], marker="x", ls="none", color="k", ms=8, mew=2,
                label="× end of a run that failed (outcome annotated)",
            )
        )  # fmt: skip
    ax_e.set_ylabel(r"$\|e\|_\infty = \max_i |q_i - q_{d,i}|$ (rad)")
    ax_s.set_ylabel(r"$\|e\|_\infty$ at $T_{k+1}^-$ (rad)")
    ax_s.set_title(
        "the per-step final error: one marker per step, just before its touchdown", fontsize=9
    )
    ax_u.set_ylabel(r"$\|u\|_2$ (N·m)")
    ax_u.set_xlabel(TIME_LABEL)
    for ax in (ax_e, ax_s, ax_u):
        ax.set_yscale("log")
        ax.grid(True, which="major", lw=0.3)
    figure_legend(fig, handles, ncols=2)
    fig.suptitle(title)
    return fig
