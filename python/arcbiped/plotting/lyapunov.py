"""V_t along a run against the jump inequality (45) of Theorem 1 (pure: arrays in, figure out)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from arcbiped.plotting.style import (
    IMPACT_LABEL,
    TIME_LABEL,
    impact_handle,
    mark_impacts,
    positive,
)

V_LABEL = (
    r"$V_t = V_z + V_\xi$ (J; $V_z = z^{\prime\top} P z^\prime$, "
    r"$V_\xi = \frac{1}{2}\xi^\top M \xi$; docs/theorem1.md)"
)
POST_LABEL = "$V_t(T_k^+)$ (at the start and after each impact)"
BOUND_LABEL = r"(45): $\delta_k V_t(T_k^+) + b_k$, the bound on $V_t(T_{k+1}^+)$"


@dataclass(frozen=True)
class LyapunovPanel:
    """One panel: V_t under one Lyapunov function and the (45) bound on its post-impact values.

    Times in s; V values dimensionless (V_t = V_z + V_ξ), each 1-D.
    """

    #: Panel title, e.g. "paper bound (as printed)".
    label: str
    #: Sample times and V_t, V_z, V_ξ per sample, (N,).
    t: ArrayLike
    v: ArrayLike
    v_z: ArrayLike
    v_xi: ArrayLike
    #: T_k and V_t(T_k⁺), k = 1..K+1 (the start and each impact).
    post_t: ArrayLike
    post_v: ArrayLike
    #: T_{k+1} and δ_k V_t(k)⁺ + b_k, k = 1..K: the (45) bound on V_t(T_{k+1}⁺).
    bound_t: ArrayLike
    bound_v: ArrayLike
    #: The continuous-phase bound on V_t(T_{k+1}⁻), k = 1..K (optional).
    pre_bound_v: ArrayLike | None = None


def plot_lyapunov(
    panels: Sequence[LyapunovPanel],
    impact_times: ArrayLike = (),
    title: str | None = None,
) -> Figure:
    """One log-scale panel per Lyapunov function: V_t (solid), V_z and V_ξ (thin), the impact
    instants (dotted), the post-impact values V_t(T_k⁺) (circles) and the (45) bound
    δ_k V_t(k)⁺ + b_k drawn at T_{k+1} against V_t(T_{k+1}⁺) (triangles, joined to it by a
    thin line), optionally the continuous-phase bound on V_t(T_{k+1}⁻) (crosses).
    """
    impacts = np.asarray(impact_times, dtype=np.float64).ravel()
    n = max(len(panels), 1)
    fig = Figure(figsize=(13, 3.6 * n), layout="constrained")
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0])
    for ax, p in zip(axes, panels, strict=False):
        t = np.asarray(p.t, dtype=np.float64).ravel()
        ax.plot(
            t,
            positive(p.v),
            color="C0",
            lw=1.4,
            label=V_LABEL,
        )
        ax.plot(t, positive(p.v_z), color="C1", lw=0.8, alpha=0.8, label="$V_z$")
        ax.plot(t, positive(p.v_xi), color="C2", lw=0.8, ls="--", alpha=0.8, label=r"$V_\xi$")
        mark_impacts(ax, impacts)
        post_t = np.asarray(p.post_t, dtype=np.float64).ravel()
        post_v = positive(p.post_v)
        ax.plot(
            post_t,
            post_v,
            "o",
            color="k",
            ms=5,
            label=POST_LABEL,
            zorder=5,
        )
        bound_t = np.asarray(p.bound_t, dtype=np.float64).ravel()
        bound_v = positive(p.bound_v)
        ax.plot(
            bound_t,
            bound_v,
            "v",
            color="C3",
            ms=7,
            label=BOUND_LABEL,
            zorder=5,
        )
        for tb, vb, vp in zip(bound_t, bound_v, post_v[1 : 1 + len(bound_t)], strict=False):
            ax.plot([tb, tb], [vp, vb], color="C3", lw=0.6, alpha=0.6)
        if p.pre_bound_v is not None:
            ax.plot(
                bound_t,
                positive(p.pre_bound_v),
                "x",
                color="C4",
                ms=6,
                label="continuous-phase bound on $V_t(T_{k+1}^-)$",
            )
        ax.set_yscale("log")
        # V_ξ is 0 right after each reset (ξ⁺ = 0): keep the axis on V_t's range
        floor = np.concatenate([positive(p.v), post_v])
        floor = floor[np.isfinite(floor)]
        if floor.size:
            ax.set_ylim(bottom=float(floor.min()) / 100.0)
        ax.set_ylabel("Lyapunov function $V$ (J)")
        ax.set_title(p.label, fontsize=10)
        ax.grid(True, which="major", lw=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(impact_handle())
    labels.append(IMPACT_LABEL)
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=8, frameon=False)
    axes[-1].set_xlabel(TIME_LABEL)
    if title:
        fig.suptitle(title)
    return fig
